#!/usr/bin/env python3
"""Build the SSD-MobileNetV2 detector graph (TF Object Detection API ssd_mobilenet_v2 layout) in
Keras and convert it to a full-int8 TFLite model.

Graph (docs/detector.md): MobileNetV2 backbone scaled by --alpha, feature maps
layer_15/expansion_output (stride 16) and layer_19 (stride 32), four extra layers of depth
512/256/256/128 (1x1 to depth/2 then 3x3 stride 2, scaled by alpha, min depth 16), a 1x1
convolutional box predictor per feature map (3 anchors on the first map, 6 on the others),
2 classes + background with sigmoid scores. Outputs: box encodings [1, N, 4] and class scores
[1, N, C+1] (N = 1554 at 240x320).

  python3 tools/nn/build_ssd.py --alpha 1.0 --input 240x320x3 -o m.tflite [--weights random|FILE]
"""
import argparse
import os
import sys

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")

VERSION = "1"
MIN_DEPTH = 16


def make_divisible(v, divisor=8, min_value=None):
    # Same rounding as MobileNetV2's reference implementation (round to the nearest multiple,
    # never more than 10% below the requested value).
    if min_value is None:
        min_value = divisor
    new_v = max(min_value, int(v + divisor / 2) // divisor * divisor)
    if new_v < 0.9 * v:
        new_v += divisor
    return new_v


def build_model(alpha, input_shape, num_classes, explicit_padding, batch_size=1, batch_norm=None):
    """The detector graph. batch_size None gives a trainable graph, and batch_norm another
    BatchNormalization class with the same weights (tools/train/train.py)."""
    import tensorflow as tf
    from tensorflow import keras
    L = keras.layers
    BN = batch_norm or L.BatchNormalization

    def conv(x, filters, k, stride, name, act=True):
        pad = "same"
        if explicit_padding and k > 1:
            # TF OD API's use_explicit_padding: fixed symmetric padding + VALID convolution.
            p = (k - 1) // 2
            x = L.ZeroPadding2D(((p, k - 1 - p), (p, k - 1 - p)), name=name + "_pad")(x)
            pad = "valid"
        x = L.Conv2D(filters, k, strides=stride, padding=pad, use_bias=False, name=name)(x)
        x = BN(name=name + "_bn")(x)
        if act:
            x = L.ReLU(6.0, name=name + "_relu6")(x)
        return x

    def dwconv(x, stride, name):
        pad = "same"
        if explicit_padding:
            x = L.ZeroPadding2D(((1, 1), (1, 1)), name=name + "_pad")(x)
            pad = "valid"
        x = L.DepthwiseConv2D(3, strides=stride, padding=pad, use_bias=False, name=name)(x)
        x = BN(name=name + "_bn")(x)
        return L.ReLU(6.0, name=name + "_relu6")(x)

    def depth(d):
        # The OD API applies min_depth (16) to the backbone's layers too.
        return make_divisible(d * alpha, 8, MIN_DEPTH)

    inp = keras.Input(shape=input_shape, batch_size=batch_size, name="image")
    x = conv(inp, depth(32), 3, 2, "layer_1")
    # (expansion t, output channels c, repeats n, first stride s) as in MobileNetV2.
    spec = [(1, 16, 1, 1), (6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2), (6, 96, 3, 1),
            (6, 160, 3, 2), (6, 320, 1, 1)]
    layer = 2
    feature_15 = None
    in_ch = depth(32)
    for t, c, n, s in spec:
        for i in range(n):
            stride = s if i == 0 else 1
            out_ch = depth(c)
            name = "layer_%d" % layer
            y = x
            if t != 1:
                y = conv(y, make_divisible(in_ch * t, 8), 1, 1, name + "_expand")
                if layer == 15:
                    feature_15 = y
            y = dwconv(y, stride, name + "_dw")
            y = conv(y, out_ch, 1, 1, name + "_project", act=False)
            if stride == 1 and in_ch == out_ch:
                y = L.Add(name=name + "_add")([x, y])
            x = y
            in_ch = out_ch
            layer += 1
    x = conv(x, make_divisible(1280 * alpha, 8), 1, 1, "layer_19")
    features = [feature_15, x]
    for i, d in enumerate([512, 256, 256, 128]):
        name = "extra_%d" % (i + 1)
        y = conv(x, max(int(d / 2 * alpha), MIN_DEPTH), 1, 1, name + "_1x1")
        x = conv(y, max(int(d * alpha), MIN_DEPTH), 3, 2, name + "_3x3")
        features.append(x)

    boxes, scores = [], []
    for i, f in enumerate(features):
        a = 3 if i == 0 else 6
        b = L.Conv2D(a * 4, 1, name="box_%d" % i)(f)
        c = L.Conv2D(a * (num_classes + 1), 1, name="cls_%d" % i)(f)
        boxes.append(L.Reshape((-1, 4), name="box_%d_reshape" % i)(b))
        scores.append(L.Reshape((-1, num_classes + 1), name="cls_%d_reshape" % i)(c))
    box = L.Concatenate(axis=1, name="box_encodings")(boxes)
    cls = L.Concatenate(axis=1, name="class_logits")(scores)
    cls = L.Activation("sigmoid", name="class_scores")(cls)
    return keras.Model(inp, [box, cls], name="ssd_mobilenet_v2_%g" % alpha)


def randomize(model, seed):
    import numpy as np
    rng = np.random.default_rng(seed)
    for layer in model.layers:
        w = layer.get_weights()
        if not w:
            continue
        if layer.__class__.__name__ == "BatchNormalization":
            gamma, beta, mean, var = w
            n = gamma.shape[0]
            layer.set_weights([rng.uniform(0.5, 1.5, n).astype("float32"),
                               rng.uniform(-0.2, 0.2, n).astype("float32"),
                               rng.uniform(-0.1, 0.1, n).astype("float32"),
                               rng.uniform(0.5, 1.5, n).astype("float32")])
        else:
            # He-style scaling keeps activations in a useful range through the deep stack.
            out = []
            for a in w:
                if a.ndim == 4:
                    fan_in = a.shape[0] * a.shape[1] * (a.shape[2] if a.shape[3] != 1 or
                                                        "Depthwise" not in layer.__class__.__name__ else 1)
                    out.append(rng.normal(0, (2.0 / fan_in) ** 0.5, a.shape).astype("float32"))
                else:
                    out.append(rng.uniform(-0.1, 0.1, a.shape).astype("float32"))
            layer.set_weights(out)


def convert(model, input_shape, seed, samples, float_io=False):
    import numpy as np
    import tensorflow as tf
    rng = np.random.default_rng(seed + 1)

    def rep():
        for _ in range(samples):
            # Images normalised to [-1, 1] as the OD API preprocessor does.
            yield [rng.uniform(-1, 1, (1,) + tuple(input_shape)).astype("float32")]

    conv = tf.lite.TFLiteConverter.from_keras_model(model)
    conv.optimizations = [tf.lite.Optimize.DEFAULT]
    conv.representative_dataset = rep
    conv.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    if not float_io:
        conv.inference_input_type = tf.int8
        conv.inference_output_type = tf.int8
    return conv.convert()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--alpha", type=float, default=1.0, help="width multiplier (1.0, 0.75, 0.5)")
    ap.add_argument("--input", default="240x320x3", help="HxWxC input shape (default 240x320x3)")
    ap.add_argument("--classes", type=int, default=2, help="object classes without background")
    ap.add_argument("--weights", default="random", help="'random' or a Keras weights file")
    ap.add_argument("--seed", type=int, default=1, help="seed of the random weights and calibration")
    ap.add_argument("--calibration", type=int, default=8, help="representative samples")
    ap.add_argument("--explicit-padding", action="store_true",
                    help="PAD + VALID convolutions instead of SAME padding")
    ap.add_argument("--float-io", action="store_true",
                    help="float input/output (QUANTIZE / DEQUANTIZE at the edges) instead of int8")
    ap.add_argument("-o", "--output", required=True, help="output .tflite")
    a = ap.parse_args(argv)
    try:
        shape = tuple(int(v) for v in a.input.lower().split("x"))
        if len(shape) != 3 or min(shape) < 1:
            raise ValueError
    except ValueError:
        ap.error("--input must be HxWxC, e.g. 240x320x3")
    if not (0.0 < a.alpha <= 1.5):
        ap.error("--alpha must be in (0, 1.5]")
    if a.classes < 1:
        ap.error("--classes must be >= 1")
    model = build_model(a.alpha, shape, a.classes, a.explicit_padding)
    if a.weights == "random":
        randomize(model, a.seed)
    else:
        if not os.path.exists(a.weights):
            sys.exit("build_ssd: weights file %s not found" % a.weights)
        model.load_weights(a.weights)
    print("build_ssd: %s, %d parameters (float graph, BN included)" % (model.name, model.count_params()))
    data = convert(model, shape, a.seed, a.calibration, a.float_io)
    with open(a.output, "wb") as f:
        f.write(data)
    print("build_ssd: wrote %s (%d bytes)" % (a.output, len(data)))


if __name__ == "__main__":
    main()
