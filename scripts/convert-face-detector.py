#!/usr/bin/env python3
"""Rewrites OpenSeeFace's face detector (mnv3_detection_opt.onnx) into operators
OpenCV 4.6's ONNX importer reads, and checks that the result gives the same maps.

The shipped file is onnxruntime's optimised graph: it uses the com.microsoft
FusedConv operator (a convolution with its activation folded in), opset-11 Clip
with its bounds as inputs, and Resize nodes whose output size is computed at run
time from Shape/Slice/Concat. OpenCV 4.6 reads none of these, so each FusedConv
becomes Conv + Relu (or Clip), each Clip takes its bounds as attributes, and each
Resize gets its output size as a constant (the input is always 1x3x224x224).
The weights are not touched. onnxruntime refuses the result (attribute bounds
are the opset-6 form of Clip), so the check compares onnxruntime on the original
with OpenCV's dnn on the result, on a random input and on the images given.

usage: scripts/convert-face-detector.py SRC.onnx OUT.onnx [IMAGE...]
needs: onnx, onnxruntime, numpy and OpenCV's Python module (benchmark-only
dependencies, not needed to build or run facetrack).
"""
import sys

import numpy as np
import onnx
import onnxruntime as ort
from onnx import helper, numpy_helper

INPUT_SIZE = 224


def resize_output_shapes(model, resizes):
    """Runs the original graph once with every Resize output exposed."""
    probe = onnx.ModelProto()
    probe.CopyFrom(model)
    for node in resizes:
        probe.graph.output.append(helper.make_tensor_value_info(node.output[0], onnx.TensorProto.FLOAT, None))
    session = ort.InferenceSession(probe.SerializeToString(), providers=["CPUExecutionProvider"])
    x = np.zeros((1, 3, INPUT_SIZE, INPUT_SIZE), np.float32)
    names = [o.name for o in session.get_outputs()]
    return {name: value.shape for name, value in zip(names, session.run(None, {"input": x}))}


def attributes(node):
    return {a.name: helper.get_attribute_value(a) for a in node.attribute}


def rewrite(model):
    graph = model.graph
    constants = {i.name: numpy_helper.to_array(i) for i in graph.initializer}
    resizes = [n for n in graph.node if n.op_type == "Resize"]
    shapes = resize_output_shapes(model, resizes)
    size_inputs = {n.input[3] for n in resizes}
    size_producers = {"Shape", "Slice"}
    nodes, new_constants = [], []
    for node in graph.node:
        if node.op_type == "FusedConv":
            attrs = attributes(node)
            activation = attrs.pop("activation")
            bounds = attrs.pop("activation_params", None)
            conv_out = node.output[0] + "_conv"
            nodes.append(helper.make_node("Conv", list(node.input), [conv_out], name=node.name + "_conv", **attrs))
            if activation == b"Relu":
                nodes.append(helper.make_node("Relu", [conv_out], list(node.output), name=node.name + "_relu"))
            elif activation == b"Clip":
                nodes.append(helper.make_node("Clip", [conv_out], list(node.output), name=node.name + "_clip",
                                              min=float(bounds[0]), max=float(bounds[1])))
            else:
                raise SystemExit(f"unexpected FusedConv activation {activation!r}")
        elif node.op_type == "Clip":
            low, high = (float(constants[name]) for name in node.input[1:3])
            nodes.append(helper.make_node("Clip", [node.input[0]], list(node.output),
                                          name=node.name or node.output[0], min=low, max=high))
        elif node.op_type == "Resize":
            sizes = node.output[0] + "_sizes"
            new_constants.append(numpy_helper.from_array(np.array(shapes[node.output[0]], np.int64), sizes))
            nodes.append(helper.make_node("Resize", list(node.input[:3]) + [sizes], list(node.output),
                                          name=node.name or node.output[0], **attributes(node)))
        elif node.op_type in size_producers or (node.op_type == "Concat" and set(node.output) & size_inputs):
            continue  # only computed the Resize sizes, now constants
        else:
            nodes.append(node)
    del graph.node[:]
    graph.node.extend(nodes)
    graph.initializer.extend(new_constants)
    del model.opset_import[:]
    model.opset_import.extend([helper.make_opsetid("", 11)])
    return model


def preprocess(image_bgr):
    import cv2
    mean = np.array([0.485, 0.456, 0.406], np.float32)
    std = np.array([0.229, 0.224, 0.225], np.float32)
    rgb = cv2.resize(image_bgr, (INPUT_SIZE, INPUT_SIZE))[:, :, ::-1].astype(np.float32) / 255.0
    return ((rgb - mean) / std).transpose(2, 0, 1)[None].copy()


def check(src_path, out_path, images):
    import cv2
    reference = ort.InferenceSession(src_path, providers=["CPUExecutionProvider"])
    net = cv2.dnn.readNetFromONNX(out_path)
    rng = np.random.default_rng(0)
    inputs = [rng.standard_normal((1, 3, INPUT_SIZE, INPUT_SIZE)).astype(np.float32)]
    inputs += [preprocess(cv2.imread(p)) for p in images]
    worst = 0.0
    for x in inputs:
        want = reference.run(["output"], {"input": x})[0]
        net.setInput(x)
        got = net.forward("output")
        worst = max(worst, float(np.abs(want - got).max()))
    print(f"{len(inputs)} inputs: largest difference from onnxruntime on the original {worst:.2e}")
    if worst > 1e-3:
        raise SystemExit("the rewritten graph does not reproduce the original")


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    src, out, images = sys.argv[1], sys.argv[2], sys.argv[3:]
    onnx.save(rewrite(onnx.load(src)), out)
    check(src, out, images)


if __name__ == "__main__":
    main()
