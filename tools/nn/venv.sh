#!/usr/bin/env bash
# Creates (or completes) the Python venv of the nn tools in build/venv, idempotently.
#   tools/nn/venv.sh            runtime tools (import, compare, golden vectors)
#   tools/nn/venv.sh --tools    also TensorFlow (build_ssd.py)
#   tools/nn/venv.sh --train    TensorFlow and Keras for tools/train and tools/eval
#   tools/nn/venv.sh --qat      --train plus tf_keras and the Model Optimization toolkit
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$root/build/venv"
req="$root/tools/nn/requirements-runtime.txt"
case "${1:-}" in
  --tools) req="$root/tools/nn/requirements-tools.txt" ;;
  --train | --qat) req="$root/tools/nn/requirements-train.txt" ;;
esac
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
# pip skips what is already installed at the pinned versions.
"$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$req"
if [ "${1:-}" = "--qat" ]; then
  "$venv/bin/python" -m pip install --disable-pip-version-check -q --no-deps \
    -r "$root/tools/nn/requirements-qat.txt"
  "$venv/bin/python" -c "import tensorflow_model_optimization, tf_keras"
fi
"$venv/bin/python" -c "import numpy, tflite, flatbuffers, ai_edge_litert" && echo "venv: $venv ready ($(basename "$req"))"
