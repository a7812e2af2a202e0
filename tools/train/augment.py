"""Photometric and geometric augmentation of grayscale frames and their boxes (TensorFlow ops).

Every random draw is stateless, from a per-sample seed, so a resumed run sees exactly the
samples the interrupted one would have seen.

Geometric: horizontal mirror (p 0.5), zoom in on a random window of 60-100 % of the frame
(p 0.4), zoom out into a frame filled with the mean grey (scale 0.6-1.0, p 0.15). Boxes are
mapped with the frame; a box that keeps under 40 % of its area or under 2 px is dropped.
Photometric: brightness +-0.15, contrast 0.6-1.5, gamma 0.7-1.4, Gaussian noise sigma 0-0.03
(of the full scale), all on [0, 1] pixels before the model's [-1, 1] scaling.
"""
import tensorflow as tf

MIN_KEEP_AREA = 0.4
MIN_SIDE_PX = 2.0


def _u(seed, k, lo=0.0, hi=1.0, shape=()):
    return tf.random.stateless_uniform(shape, seed=seed + tf.constant([0, k], tf.int64) * 7919,
                                       minval=lo, maxval=hi)


def _mirror(img, boxes, seed):
    flip = _u(seed, 1) < 0.5
    img = tf.cond(flip, lambda: img[:, ::-1], lambda: img)
    mirrored = tf.stack([boxes[:, 0], 1.0 - boxes[:, 3], boxes[:, 2], 1.0 - boxes[:, 1]], 1)
    return img, tf.where(flip, mirrored, boxes)


def _window(img, boxes, seed):
    """Zoom in (window inside the frame) or out (frame inside a larger window), else identity:
    (y0, x0, side) of the window in frame units."""
    r = _u(seed, 2)
    s_in = _u(seed, 3, 0.6, 1.0)
    s_out = 1.0 / _u(seed, 4, 0.6, 1.0)
    s = tf.where(r < 0.4, s_in, tf.where(r < 0.55, s_out, 1.0))
    y0 = _u(seed, 5) * (1.0 - s)
    x0 = _u(seed, 6) * (1.0 - s)
    return y0, x0, s


def _reframe(img, boxes, seed):
    h, w = tf.shape(img)[0], tf.shape(img)[1]
    y0, x0, s = _window(img, boxes, seed)
    crop = tf.stack([y0, x0, y0 + s, x0 + s])[None]
    mean = tf.reduce_mean(img)
    out = tf.image.crop_and_resize(img[None, :, :, None] - mean, crop, [0], [h, w],
                                   extrapolation_value=0.0)[0, :, :, 0] + mean
    b = (boxes - tf.stack([y0, x0, y0, x0])) / s
    clipped = tf.clip_by_value(b, 0.0, 1.0)
    area = lambda t: (t[:, 2] - t[:, 0]) * (t[:, 3] - t[:, 1])
    keep = (area(clipped) >= MIN_KEEP_AREA * tf.maximum(area(b), 1e-9)) & \
        ((clipped[:, 2] - clipped[:, 0]) * tf.cast(h, tf.float32) >= MIN_SIDE_PX) & \
        ((clipped[:, 3] - clipped[:, 1]) * tf.cast(w, tf.float32) >= MIN_SIDE_PX)
    return out, clipped, keep


def _photometric(img, seed):
    img = img + _u(seed, 7, -0.15, 0.15)
    mean = tf.reduce_mean(img)
    img = (img - mean) * _u(seed, 8, 0.6, 1.5) + mean
    img = tf.pow(tf.clip_by_value(img, 0.0, 1.0), _u(seed, 9, 0.7, 1.4))
    sigma = _u(seed, 10, 0.0, 0.03)
    noise = tf.random.stateless_normal(tf.shape(img), seed=seed + tf.constant([3, 11], tf.int64))
    return tf.clip_by_value(img + sigma * noise, 0.0, 1.0)


def augment(img_u8, boxes, labels, seed):
    """img_u8 [H, W] uint8, boxes [M, 4] normalised corners, labels [M], seed [2] int64 ->
    image [H, W] float in [0, 1], boxes, labels (boxes that left the frame dropped)."""
    img = tf.cast(img_u8, tf.float32) / 255.0
    img, boxes = _mirror(img, boxes, seed)
    img, boxes, keep = _reframe(img, boxes, seed)
    img = _photometric(img, seed)
    return img, tf.boolean_mask(boxes, keep), tf.boolean_mask(labels, keep)


def to_model_input(img01):
    """[.., H, W] frame in [0, 1] -> [.., H, W, 3] in [-1, 1] (the gray frame in all three
    channels, the OD API's scaling: docs/detector.md)."""
    x = img01 * 2.0 - 1.0
    return tf.repeat(x[..., None], 3, axis=-1)
