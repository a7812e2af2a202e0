#!/bin/sh
# Stands in for qemu-system-arm in sim_fail_pil_bad_bytes: text on the serial port, no frames.
echo "this is not a link frame"
exec sleep 60
