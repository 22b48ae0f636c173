#!/usr/bin/env bash
# Cross-compiles an exported e-puck2 module (DIR/swarm_controller.c) for the e-puck2's main
# processor (STM32F407: Cortex-M4F, hard float) with warnings as errors, and reports its code,
# data and stack sizes. Fails when Debian's gcc-arm-none-eabi is missing (scripts/setup-deps
# --test installs it), when the module needs more of the C library than expf and floorf (and,
# with the connectivity layer, sqrtf, sinf, cosf and atan2f: no malloc, no stdio), or when it
# has data or bss (its only state is the caller's smc_state, whose size it reports).
set -euo pipefail
dir=$1
cc=arm-none-eabi-gcc
if ! command -v "$cc" >/dev/null; then
  echo "FAIL: $cc not found (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi)" >&2
  exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
flags=(-std=c99 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2
       -Wall -Wextra -Werror -Wpedantic -Wdouble-promotion -Wconversion -Wshadow -fstack-usage)
echo "$cc ${flags[*]}"
"$cc" "${flags[@]}" -c "$dir/swarm_controller.c" -o "$out/swarm_controller.o"
arm-none-eabi-size "$out/swarm_controller.o"
read -r text data bss _ < <(arm-none-eabi-size "$out/swarm_controller.o" | tail -1)
echo "code and constants (flash): $text bytes; data: $data bytes; bss: $bss bytes"
echo "stack per function (bytes):"
sed 's/^/  /' "$out/swarm_controller.su"
if [ "$data" != 0 ] || [ "$bss" != 0 ]; then
  echo "FAIL: the module has state of its own (data $data, bss $bss)" >&2
  exit 1
fi
undefined=$(arm-none-eabi-nm -u "$out/swarm_controller.o" | awk '{print $2}' | sort | tr '\n' ' ')
echo "needs: $undefined"
for sym in $undefined; do
  case "$sym" in
    expf | floorf) ;;
    sqrtf | sinf | cosf | atan2f) grep -q '^#define SMC_LAYER 1' "$dir/swarm_controller.h" ||
      { echo "FAIL: the module needs $sym without the connectivity layer" >&2; exit 1; } ;;
    *) echo "FAIL: the module needs $sym (only expf, floorf and the layer's sqrtf, sinf, cosf," \
         "atan2f are allowed)" >&2; exit 1 ;;
  esac
done
# the caller's state per robot, as the target lays it out
printf '#include "swarm_controller.h"\nconst smc_state smc_state_size_probe;\n' >"$out/probe.c"
"$cc" "${flags[@]}" -I"$dir" -c "$out/probe.c" -o "$out/probe.o"
size=$(arm-none-eabi-nm -S "$out/probe.o" | awk '/smc_state_size_probe/ {print $2}')
echo "smc_state (per robot): $((16#$size)) bytes"
echo "ok: cross-compiled for the Cortex-M4F with -Werror"
