# entropy_explorer — the user's commands. See README.md.
#   make run    install what is missing, build, run the full system on the default world
#   make test   install what is missing, build, run every unit test and rostest
#   make bench  build and run the Google Benchmark programs (JSON and numbers.json in bench-results/)
#   make compare  goal selectors: time and path to 95 % coverage over worlds x seeds
#   make evaluate [QUICK=1]  rerun the report's experiments into runs/eval-*/report.md
#   make teleop-bag  a scripted keyboard teleop run (a key plan sent to teleop_keyboard), recorded
#   make slam   graph SLAM of the real Intel log (slam_from_bag), scored with its relations
#   make readme-numbers [FROM=a/numbers.json ...]  README's measured sections from numbers.json
SHELL := /bin/bash
ROOT := $(CURDIR)
# A dot-directory: roslaunch/rosrun search the package folder following links, and would
# otherwise loop through the workspace's link back to this folder.
WS := $(ROOT)/build/.ws
# Debian's ROS lives in /usr; a pyenv/conda python3 earlier in PATH breaks catkin's CMake.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
# Keep every ROS process on the loopback interface unless the user says otherwise.
export ROS_HOSTNAME ?= localhost
export ROS_MASTER_URI ?= http://localhost:11311
export ROS_IP :=
export PYTHONDONTWRITEBYTECODE := 1
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS ?= 2

DEBS := build-essential cmake ros-core-dev catkin libnodeletlib-dev libnodeletlib-tools libnodelet-dev \
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev librosbag-dev python3-rosbag \
  librostest-dev python3-rostest rosbash ros-nav-msgs ros-sensor-msgs ros-visualization-msgs \
  ros-geometry-msgs ros-std-srvs ros-message-generation ros-message-runtime rviz xvfb \
  liboctomap-dev libopencv-dev libeigen3-dev libyaml-cpp-dev libbenchmark-dev libgtest-dev \
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-tf2-msgs python3-std-msgs \
  python3-visualization-msgs python3-numpy python3-matplotlib python3-pil python3-yaml imagemagick ffmpeg \
  x11-utils ccache libceres-dev iproute2 util-linux parallel tmux

CATKIN_ARGS := -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
# ccache (in DEBS) keeps compiles across builds and clones: paths under the clone are hashed
# relative to it, so another clone of the same sources builds from the cache.
export CCACHE_BASEDIR ?= $(ROOT)

.PHONY: deps workspace build test run bench teleop teleop-bag evaluate clean

deps:
	@missing=""; for p in $(DEBS); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "Installing missing Debian packages:$$missing"; \
	  $(SUDO) apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $$missing; \
	fi

# The package goes into the workspace as a directory of links to the checkout's top-level
# entries, without build/ (the workspace itself), runs/ and bench-results/: one link to the
# whole checkout would contain the workspace, and rosrun's `find -L` would print "File system
# loop detected" on every call. Links to entries that are gone are removed.
PKG_LINK_SKIP := build runs bench-results
workspace:
	@pkg=$(WS)/src/entropy_explorer; mkdir -p $(WS)/src; \
	  if [ -L $$pkg ]; then rm $$pkg; fi; mkdir -p $$pkg; \
	  for f in $$pkg/* $$pkg/.[!.]*; do \
	    if [ -L "$$f" ] && [ ! -e "$$f" ]; then rm "$$f"; fi; \
	  done; \
	  for f in $(ROOT)/*; do \
	    n=$$(basename "$$f"); \
	    case " $(PKG_LINK_SKIP) " in *" $$n "*) continue;; esac; \
	    ln -sfn "$$f" "$$pkg/$$n"; \
	  done

build: deps workspace
	cd $(WS) && catkin_make $(CATKIN_ARGS) -DBUILD_BENCHMARKS=OFF -j$(JOBS)

test: build
	@rm -rf $(WS)/build/test_results
	@cd $(WS) && source devel/setup.bash && \
	  catkin_make $(CATKIN_ARGS) -j$(JOBS) tests > $(WS)/build_tests.log 2>&1 || { tail -n 60 $(WS)/build_tests.log; echo "0 passed, 1 failed"; exit 1; }
	@cd $(WS) && source devel/setup.bash && $(ROOT)/scripts/sealed.sh catkin_make $(CATKIN_ARGS) -j1 run_tests; \
	  catkin_test_results build/test_results; \
	  /usr/bin/python3 $(ROOT)/scripts/test_summary.py build/test_results

run: build
	@source $(WS)/devel/setup.bash && $(ROOT)/scripts/run.sh $(ARGS)

teleop: build
	@source $(WS)/devel/setup.bash && roslaunch entropy_explorer teleop.launch $(ARGS)

# A scripted keyboard teleop (no person): the keys of PLAN (default config/teleop/<WORLD>_plan.txt)
# sent to teleop_keyboard under tmux while teleop.launch records; TELEOP_BAG=OUT/teleop.bag for
# make evaluate.
teleop-bag: build
	@source $(WS)/devel/setup.bash && /usr/bin/python3 $(ROOT)/scripts/make_teleop_bag.py \
	  --world $(or $(WORLD),default) --seed $(or $(SEED),0) $(if $(PLAN),--plan $(PLAN)) $(if $(OUT),--out $(OUT))

evaluate: build
	@source $(WS)/devel/setup.bash && /usr/bin/python3 $(ROOT)/scripts/evaluate.py \
	  $(if $(QUICK),--quick) $(if $(TELEOP_BAG),--teleop-bag $(TELEOP_BAG)) $(ARGS)

# The Google Benchmark programs are bench/*_bench.cpp (movingai_bench, a tool with its own
# usage, is not one of them).
# bench-results/numbers.json (kind bench, for make readme-numbers): every benchmark of the programs
# that ran, from their JSON, with the provenance taken before the build (scripts/bench_numbers.py).
BR := $(ROOT)/bench-results
bench: deps workspace
	@mkdir -p $(BR) && rm -f $(BR)/*.json && \
	  /usr/bin/python3 $(ROOT)/scripts/provenance.py --command "make bench" > $(BR)/provenance.json
	cd $(WS) && catkin_make $(CATKIN_ARGS) -DBUILD_BENCHMARKS=ON -j$(JOBS)
	@status=0; ran=""; failed=""; \
	for src in $(ROOT)/bench/*_bench.cpp; do \
	  name=$$(basename $$src .cpp); b=$(WS)/devel/lib/entropy_explorer/$$name; echo "== $$name"; \
	  if $$b --benchmark_out=$(BR)/$$name.json --benchmark_out_format=json; then ran="$$ran $(BR)/$$name.json"; \
	  else status=1; failed="$$failed $$name"; fi; \
	done; \
	/usr/bin/python3 $(ROOT)/scripts/bench_numbers.py --provenance $(BR)/provenance.json \
	  --out $(BR)/numbers.json --failed $$failed -- $$ran || status=1; \
	cd $(WS) && catkin_make $(CATKIN_ARGS) -DBUILD_BENCHMARKS=OFF > /dev/null; exit $$status

# Exploration quality of the goal selectors: every WORLDS x SEEDS x SELECTORS run of
# explore.launch (COMPARE_JOBS at a time), runs.csv + table.md in OUT (default runs/<stamp>-compare).
SEEDS ?= 1-10
WORLDS ?= default,maze,generated:1,generated:2,generated:3
SELECTORS ?= entropy,frontier,entropy_gain
COMPARE_JOBS ?= 2
MAX_SIM_TIME ?= 600
.PHONY: compare
# N runs drawn from a seeded generator (worlds small to building scale, variants, faults);
# exits 1 when any run crashed, hung, collided while localized, diverged or stopped early.
N ?= 200
SOAK_JOBS ?= 2
.PHONY: soak
soak: build
	@source $(WS)/devel/setup.bash && /usr/bin/python3 $(ROOT)/scripts/soak.py --n $(N) \
	  --seed $(or $(SEED),1) --jobs $(SOAK_JOBS) $(if $(OUT),--out $(OUT))

# Extra GNU parallel options for every sweep (compare, evaluate): --resume, --sshloginfile FILE.
export PARALLEL_ARGS
compare: build
	@source $(WS)/devel/setup.bash && /usr/bin/python3 $(ROOT)/scripts/compare_selectors.py \
	  --seeds $(SEEDS) --worlds $(WORLDS) --selectors $(SELECTORS) --jobs $(COMPARE_JOBS) \
	  --max-sim-time $(MAX_SIM_TIME) $(if $(OUT),--out $(OUT)) $(if $(REUSE),--reuse) \
	  $(if $(EXTRA),--extra '$(EXTRA)')

# Graph SLAM of a real laser log (default: the Intel Research Lab log in ../shared), scored
# with the SLAM benchmark's relations next to the raw odometry; maps side by side in SLAM_OUT.
SLAM_DATA ?= $(ROOT)/../shared/data/slam2d
SLAM_BAG ?= $(SLAM_DATA)/intel.bag
SLAM_RELATIONS ?= $(SLAM_DATA)/intel.relations
SLAM_OUT ?= $(ROOT)/runs/slam
.PHONY: slam
slam: build
	@mkdir -p $(SLAM_OUT) && source $(WS)/devel/setup.bash && bin=$(WS)/devel/lib/entropy_explorer && \
	  $$bin/slam_from_bag $(SLAM_BAG) --out $(SLAM_OUT)/slam $(SLAM_ARGS) && \
	  $$bin/map_from_bag $(SLAM_BAG) --out $(SLAM_OUT)/odometry --fixed-frame odom --resolution 0.05 --max-range 20 > /dev/null && \
	  convert \( $(SLAM_OUT)/odometry.pgm -resize 1000x1000 \) \( $(SLAM_OUT)/slam.pgm -resize 1000x1000 \) \
	    -gravity center -background gray +append $(SLAM_OUT)/odometry_vs_slam.png && \
	  if [ -f $(SLAM_RELATIONS) ]; then \
	    echo "== relations error, odometry"; $$bin/relations_error $(SLAM_OUT)/slam.odom.tum $(SLAM_RELATIONS); \
	    echo "== relations error, slam_from_bag"; $$bin/relations_error $(SLAM_OUT)/slam.tum $(SLAM_RELATIONS); \
	  fi && echo "maps: $(SLAM_OUT)/odometry_vs_slam.png (odometry left, SLAM right)"

# README.md's marked sections (<!-- numbers:KIND begin/end -->) from numbers.json files: the
# newest of each kind under runs/, or the FROM files, copied to doc/numbers/ (committed).
.PHONY: readme-numbers
readme-numbers:
	@/usr/bin/python3 $(ROOT)/scripts/readme_numbers.py $(if $(FROM),--from $(FROM))

clean:
	rm -rf build bench-results
