"""A BatchNormalization layer whose training pass is TensorFlow's fused kernel.

Keras 3's TensorFlow backend normalises a batch with separate moment and arithmetic ops; on a
CPU the fused kernel (FusedBatchNormV3) trains the detector about 15 % faster. The layer keeps
Keras' weights (gamma, beta, moving mean, moving variance) and their names, so its weights load
into the plain graph of tools/nn/build_ssd.py, and its inference pass is Keras' own.
"""
import keras
import tensorflow as tf


class FusedBatchNormalization(keras.layers.BatchNormalization):
    def call(self, inputs, training=None, mask=None):
        if not training or len(inputs.shape) != 4 or self.axis not in (-1, 3):
            return super().call(inputs, training=training, mask=mask)
        empty = tf.constant([], tf.float32)
        y, mean, var, _, _, _ = tf.raw_ops.FusedBatchNormV3(
            x=inputs, scale=self.gamma, offset=self.beta, mean=empty, variance=empty,
            epsilon=self.epsilon, exponential_avg_factor=1.0, data_format="NHWC",
            is_training=True)
        m = self.momentum
        self.moving_mean.assign(self.moving_mean * m + mean * (1.0 - m))
        self.moving_variance.assign(self.moving_variance * m + var * (1.0 - m))
        return y
