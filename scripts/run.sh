#!/usr/bin/env bash
# `make run`: run the system on a world, record a bag, show it in RViz (live when there is a
# display, captured offscreen to PNG frames + MP4 when there is none), print a summary.
# Environment knobs: WORLD (default), SEED (0), RTF (real_time_factor), LAUNCH (launch file),
# RUN_DIR (output folder), CAPTURE_INTERVAL_S (sim seconds between frames), EXTRA_ARGS.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
launch_file="${LAUNCH:-explore.launch}"
world="${WORLD:-default}"
seed="${SEED:-0}"
out="${RUN_DIR:-$here/runs/$(date +%Y%m%d-%H%M%S)-$world-seed$seed}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
pids=()
cleanup() {
  for ((i=${#pids[@]}-1; i>=0; i--)); do kill "${pids[$i]}" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

# A private master on a free loopback port, so a run never collides with another ROS system.
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port" ROS_HOSTNAME=localhost
unset ROS_IP
roscore -p "$port" > "$out/roscore.log" 2>&1 & pids+=($!)
for _ in $(seq 100); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
rosparam set /use_sim_time true

live=false
display=""
if [ -n "${DISPLAY:-}" ] && xdpyinfo > /dev/null 2>&1; then
  live=true
  rtf="${RTF:-2.0}"
  echo "Display $DISPLAY found: RViz opens live."
else
  rtf="${RTF:-5.0}"
  for n in $(seq 90 120); do [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] || { display=":$n"; break; }; done
  echo "No display: RViz runs offscreen on Xvfb $display, frames go to $out/frames"
  Xvfb "$display" -screen 0 1200x800x24 -nolisten tcp > "$out/xvfb.log" 2>&1 & pids+=($!)
  for _ in $(seq 50); do DISPLAY="$display" xdpyinfo > /dev/null 2>&1 && break; sleep 0.2; done
  DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 rviz -d "$here/rviz/explore.rviz" > "$out/rviz.log" 2>&1 & pids+=($!)
  sleep 5
  /usr/bin/python3 "$here/scripts/capture_frames.py" _display:="$display" _out_dir:="$out/frames" \
    _interval_s:="${CAPTURE_INTERVAL_S:-2.0}" > "$out/capture.log" 2>&1 & pids+=($!)
fi

echo "Running $launch_file on world '$world' (seed $seed, real_time_factor $rtf); logs in $out"
status=0
extra=()
[ "$launch_file" = explore.launch ] && extra+=(results:="$out/results.json" save_map:="$out/map")
roslaunch entropy_explorer "$launch_file" world:="$world" seed:="$seed" real_time_factor:="$rtf" \
  rviz:="$live" record:="$out/run.bag" "${extra[@]}" ${EXTRA_ARGS:-} 2>&1 | tee "$out/launch.log" || status=${PIPESTATUS[0]}
sleep 1
if [ -n "$display" ]; then
  import -display "$display" -window root "$out/final.png" || true
  if ls "$out"/frames/frame_*.png > /dev/null 2>&1; then
    ffmpeg -loglevel error -y -framerate 4 -i "$out/frames/frame_%05d.png" -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" \
      -pix_fmt yuv420p "$out/run.mp4" || true
  fi
fi
echo
echo "==== summary ===="
[ -f "$out/run.bag" ] && /usr/bin/python3 "$here/scripts/summarize_run.py" "$out/run.bag" || echo "no bag was written"
if [ -f "$out/results.json" ]; then
  /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("stop reason:      %s after %.1f s sim (%.1fx real time)" % (d["stop_reason"], d["sim_time_s"], d["real_time_factor"])); print("coverage:         %.3f (95%% at %s s)" % (d["coverage"], d["time_to_coverage_s"]["0.95"]))' "$out/results.json" || true
  echo "results:          $out/results.json"
fi
ls "$out"/map.pgm > /dev/null 2>&1 && echo "map:              $out/map.pgm, map.yaml, map.bt"
echo "bag:              $out/run.bag"
if [ -n "$display" ]; then
  echo "frames:           $out/frames/ ($(ls "$out"/frames 2>/dev/null | wc -l) PNG)"
  echo "final frame:      $out/final.png"
  [ -f "$out/run.mp4" ] && echo "video:            $out/run.mp4"
fi
exit $status
