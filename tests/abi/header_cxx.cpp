// The header compiles as C++ too, with every warning an error.
#include "facetrack.h"

static_assert(sizeof(ft_state) > 0, "ft_state complete");
int header_cxx_marker() { return FT_VERSION_MAJOR; }
