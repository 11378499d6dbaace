#!/usr/bin/env bash
# `make run`: run the system on a world, record a bag, show it in RViz (live when there is a
# display, captured offscreen to PNG frames + MP4 when there is none), print a summary.
# Environment knobs: WORLD (default), SEED (0), RTF (real_time_factor), LAUNCH (launch file),
# RUN_DIR (output folder), CAPTURE_INTERVAL_S (sim seconds between frames), CAPTURE_SIZE (WxH),
# XVFB_DISPLAY (a fixed display such as :77; default: the first free one), RVIZ_TIMEOUT_S, EXTRA_ARGS.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
# The whole session (master, launch, RViz, capture) in a network namespace with only loopback
# (scripts/sealed.sh; EE_SEALED=0 opts out, e.g. for an X display reached over TCP).
if [ "${EE_SEALED_NS:-0}" != 1 ]; then exec "$here/scripts/sealed.sh" "$0" "$@"; fi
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
capture_ok=false
if [ -n "${DISPLAY:-}" ] && xdpyinfo > /dev/null 2>&1; then
  live=true
  rtf="${RTF:-2.0}"
  echo "Display $DISPLAY found: RViz opens live."
else
  rtf="${RTF:-5.0}"
  size="${CAPTURE_SIZE:-1024x768}"
  if [ -n "${XVFB_DISPLAY:-}" ]; then
    display="$XVFB_DISPLAY"
    Xvfb "$display" -screen 0 "${size}x24" -nolisten tcp > "$out/xvfb.log" 2>&1 & pids+=($!)
  else
    # -displayfd: Xvfb takes the first free display number itself (no race with other runs).
    rm -f "$out/xvfb.display"
    Xvfb -displayfd 3 -screen 0 "${size}x24" -nolisten tcp 3> "$out/xvfb.display" > "$out/xvfb.log" 2>&1 & pids+=($!)
    for _ in $(seq 50); do [ -s "$out/xvfb.display" ] && break; sleep 0.2; done
    display=":$(head -n1 "$out/xvfb.display" 2>/dev/null)"
  fi
  for _ in $(seq 50); do DISPLAY="$display" xdpyinfo > /dev/null 2>&1 && break; sleep 0.2; done
  if ! DISPLAY="$display" xdpyinfo > /dev/null 2>&1; then
    echo "ERROR: Xvfb did not start on display '$display' (see $out/xvfb.log): no capture" >&2
    display=""
  else
    echo "No display: RViz runs offscreen on Xvfb $display, frames go to $out/frames"
    world_file="$world"
    case "$world" in */*) ;; *) world_file="$here/config/worlds/$world.yaml" ;; esac
    rviz_file="$out/explore.rviz"
    /usr/bin/python3 "$here/scripts/rviz_config.py" "$world_file" "$here/rviz/explore.rviz" "$rviz_file" \
      --width "${size%x*}" --height "${size#*x}" --hide-panels || rviz_file="$here/rviz/explore.rviz"
    /usr/bin/python3 "$here/scripts/viz_trails.py" > "$out/viz_trails.log" 2>&1 & pids+=($!)
    DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 rviz --fullscreen -d "$rviz_file" > "$out/rviz.log" 2>&1 & pids+=($!)
    rviz_pid=$!
    # RViz is ready once it has subscribed its displays' topics; software GL under load can take
    # well over ten seconds to get there.
    if /usr/bin/python3 - "${RVIZ_TIMEOUT_S:-120}" "$rviz_pid" <<'PY'
import os, sys, time
import rosgraph
deadline = time.time() + float(sys.argv[1])
master = rosgraph.Master("/run_sh")
while time.time() < deadline:
    if not os.path.exists("/proc/%s" % sys.argv[2]):
        sys.exit(1)
    try:
        subs = master.getSystemState()[1]
        if any(t == "/map" and any(n.startswith("/rviz") for n in nodes) for t, nodes in subs):
            sys.exit(0)
    except Exception:
        pass
    time.sleep(0.3)
sys.exit(1)
PY
    then
      capture_ok=true
      sleep 2
      /usr/bin/python3 "$here/scripts/capture_frames.py" _display:="$display" _out_dir:="$out/frames" \
        _interval_s:="${CAPTURE_INTERVAL_S:-5.0}" > "$out/capture.log" 2>&1 & pids+=($!)
      capture_pid=$!
    else
      echo "ERROR: RViz did not come up on $display within ${RVIZ_TIMEOUT_S:-120} s (see $out/rviz.log): no capture" >&2
      tail -n 5 "$out/rviz.log" >&2 || true
    fi
  fi
fi

# Provenance (commit, date, machine, command) of the code that is about to run, for numbers.json.
cmd="WORLD=$world SEED=$seed RTF=$rtf LAUNCH=$launch_file${EXTRA_ARGS:+ EXTRA_ARGS='$EXTRA_ARGS'} scripts/run.sh $*"
/usr/bin/python3 "$here/scripts/provenance.py" --command "${cmd% }" > "$out/provenance.json" || true
echo "Running $launch_file on world '$world' (seed $seed, real_time_factor $rtf); logs in $out"
status=0
extra=()
[ "$launch_file" = explore.launch ] && extra+=(results:="$out/results.json" save_map:="$out/map")
roslaunch entropy_explorer "$launch_file" world:="$world" seed:="$seed" real_time_factor:="$rtf" \
  rviz:="$live" record:="$out/run.bag" "${extra[@]}" ${EXTRA_ARGS:-} 2>&1 | tee "$out/launch.log" || status=${PIPESTATUS[0]}
if $capture_ok; then
  kill -INT "$capture_pid" 2>/dev/null || true
  wait "$capture_pid" 2>/dev/null || true
  sleep 1
  # The final frame: RViz keeps the last map, trails and poses after the launch has ended.
  import -display "$display" -window root "$out/final.png" || true
  if ls "$out"/frames/frame_*.png > /dev/null 2>&1; then
    n=$(ls "$out"/frames/frame_*.png | wc -l)
    if [ -f "$out/final.png" ]; then
      cp "$out/final.png" "$(printf '%s/frames/frame_%05d.png' "$out" "$n")"
      echo "$n,final" >> "$out/frames/frames.csv"
    fi
    ffmpeg -loglevel error -y -framerate 4 -i "$out/frames/frame_%05d.png" -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" \
      -pix_fmt yuv420p "$out/run.mp4" || true
  fi
fi
echo
echo "==== summary ===="
summary=("$out/run.bag" --numbers "$out/numbers.json")
[ -s "$out/provenance.json" ] && summary+=(--provenance "$out/provenance.json")
[ -f "$out/results.json" ] && summary+=(--results "$out/results.json")
[ -f "$out/run.bag" ] && /usr/bin/python3 "$here/scripts/summarize_run.py" "${summary[@]}" || echo "no bag was written"
if [ -f "$out/results.json" ]; then
  echo "results:          $out/results.json"
elif [ "$launch_file" = explore.launch ]; then
  # roslaunch exits 0 even when the nodelet manager died; the missing results tell.
  echo "results:          NONE written: the run did not finish (see $out/launch.log)"
  [ "$status" -eq 0 ] && status=1
fi
ls "$out"/map.pgm > /dev/null 2>&1 && echo "map:              $out/map.pgm, map.yaml, map.bt"

if $capture_ok; then
  echo "frames:           $out/frames/ ($(ls "$out"/frames/*.png 2>/dev/null | wc -l) PNG, sim times in frames.csv)"
  grep -h "^capture_frames:" "$out/capture.log" | sed 's/^/                  /' || true
  echo "final frame:      $out/final.png"
  [ -f "$out/run.mp4" ] && echo "video:            $out/run.mp4"
elif ! $live; then
  echo "frames:           none (the offscreen capture did not start; see the ERROR above)"
fi
exit $status
