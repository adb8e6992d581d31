#!/bin/sh
# rt-camera: SIGINT / SIGTERM during setup end the process at once, by the signal (exit 130 / 143
# from the shell), with "<SIG> during setup, exiting" (#17: a large resize took 39 s to honour
# Ctrl-C). Timing-free: the sink is a FIFO nobody reads, so setup blocks in the sink's open()
# forever, and the signal is sent only once the main thread waits for signals in
# rt_sigtimedwait (/proc/PID/syscall: 128 on x86_64, 137 on aarch64), which it does only with the
# stop signals blocked and the setup thread started; before that a SIGINT may still meet the
# SIG_IGN a background job inherits. Neither a slow nor a fast machine changes what happens.
# Usage: signal_during_setup.sh RT_CAMERA WORK_DIR
set -u
cam=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir" && mkfifo "$dir/fifo" || exit 1
taking_signals() {  # $1: pid
  case "$(cut -d' ' -f1 /proc/"$1"/syscall 2>/dev/null)" in
    128 | 137) [ "$(cat /proc/"$1"/comm 2>/dev/null)" = rt-camera ] ;;
    *) return 1 ;;
  esac
}
for s in INT TERM; do
  "$cam" --source synthetic --size 320x240 --warp rotate:3 --frames 1 --sink "y4m:$dir/fifo" &
  pid=$!
  # The test's TIMEOUT guards a hang; an early exit is caught by kill -0.
  until taking_signals $pid || ! kill -0 $pid 2>/dev/null; do sleep 0.05; done
  kill -$s $pid
  wait $pid
  echo "exit $?"
done
