// --config KEY=VALUE[,KEY=VALUE...] of kernel-eval and eval-pose: the filter
// settings an experiment may change, by their KernelConfig names (bools as
// 0/1, counts truncated). Throws UsageError for an unknown key or a bad number.
#pragma once

#include <string>

#include "kernel/face_kernel.h"

namespace ft::cli {

void apply_kernel_config(KernelConfig& config, const std::string& list);

}  // namespace ft::cli
