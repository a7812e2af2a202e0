#!/bin/sh
# Stands in for qemu-system-arm in sim_fail_pil_stall: takes the serial port and never answers.
exec sleep 60
