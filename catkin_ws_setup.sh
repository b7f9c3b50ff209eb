#!/usr/bin/env bash
# One-command setup of the NIFTi catkin workspace on Debian 12.
#
#   bash catkin_ws_setup.sh [--skip-install]              install + build
#   bash catkin_ws_setup.sh test [--skip-install]         install + build + every test
#   bash catkin_ws_setup.sh demo [--skip-install] [--duration S] [--world NAME]
#                                                         install + build + headless default mission
#
# Idempotent: a second run on a set-up machine only checks and rebuilds what changed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PACKAGE_LIST="$ROOT/tools/debian-packages.txt"
REQUIREMENTS="$ROOT/tools/requirements.txt"
VENV="$ROOT/.venv"
BUILD_DIR="$ROOT/build"
RESULTS_DIR="$BUILD_DIR/test_results"

usage() {
  cat <<EOF
usage: bash catkin_ws_setup.sh [VERB] [OPTIONS]

verbs:
  (none)     install the Debian and PyPI dependencies, then build the workspace (Release)
  test       install + build + run every test (pytest, gtest, rostest); prints 'N passed, N failed'
  demo       install + build + launch the default mission headless (launch/demo.launch)

options:
  --skip-install   do not check or install dependencies
  --duration S     demo only: stop the demo after S seconds of wall time (default: run until Ctrl-C)
  --world NAME     demo only: simulator world name or path to a world.yaml
  -h, --help       show this help
EOF
}

log() { printf '[catkin_ws_setup] %s\n' "$*"; }
die_usage() { printf 'catkin_ws_setup.sh: %s\n\n' "$1" >&2; usage >&2; exit 2; }

VERB=build
SKIP_INSTALL=0
DURATION=""
WORLD=""
verb_given=0
while [ $# -gt 0 ]; do
  case "$1" in
    test|demo)
      [ "$verb_given" = 0 ] || die_usage "only one verb allowed"
      VERB="$1"; verb_given=1 ;;
    --skip-install) SKIP_INSTALL=1 ;;
    --duration)
      [ $# -ge 2 ] || die_usage "--duration needs a number of seconds"
      [[ "$2" =~ ^[0-9]+([.][0-9]+)?$ ]] || die_usage "--duration needs a number of seconds, got '$2'"
      DURATION="$2"; shift ;;
    --world)
      [ $# -ge 2 ] || die_usage "--world needs a world name or path"
      WORLD="$2"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
  shift
done
if [ "$VERB" != demo ] && { [ -n "$DURATION" ] || [ -n "$WORLD" ]; }; then
  die_usage "--duration and --world go with the demo verb"
fi

# Debian's ROS and its CMake must see Debian's python3, never a pyenv or other interpreter first on PATH.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi
}

wanted_packages() {
  sed -e 's/#.*//' -e 's/[[:space:]]//g' "$PACKAGE_LIST" | grep -v '^$'
}

install_debian_packages() {
  local missing=() pkg status
  while read -r pkg; do
    status="$(dpkg-query -W -f='${db:Status-Abbrev}' "$pkg" 2>/dev/null || true)"
    [ "${status:0:2}" = "ii" ] || missing+=("$pkg")
  done < <(wanted_packages)
  if [ ${#missing[@]} -eq 0 ]; then
    log "Debian packages: all $(wanted_packages | wc -l) present"
    return
  fi
  log "Debian packages: installing ${#missing[@]} missing: ${missing[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

install_venv() {
  if [ ! -x "$VENV/bin/python" ]; then
    log "creating virtualenv $VENV (Debian python3, --system-site-packages)"
    /usr/bin/python3 -m venv --system-site-packages "$VENV"
  fi
  local want have
  want="$(sha256sum "$REQUIREMENTS" | cut -d' ' -f1)"
  have="$(cat "$VENV/.requirements.sha256" 2>/dev/null || true)"
  if [ "$want" != "$have" ]; then
    log "virtualenv: installing $REQUIREMENTS"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$REQUIREMENTS"
    echo "$want" > "$VENV/.requirements.sha256"
  else
    log "virtualenv: requirements up to date"
  fi
}

build_workspace() {
  local targets=("$@")
  log "building the workspace (Release) ${targets[*]:-}"
  cd "$ROOT"
  mkdir -p "$BUILD_DIR"
  # catkin_make creates src/CMakeLists.txt (a link to catkin's toplevel.cmake) on first use.
  # The venv's python (Debian's python3 with the PyPI packages beside Debian's): catkin writes it into the
  # devel relay of every node script, so that rosrun and roslaunch run nodes that see pocketsphinx & co.
  catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE="$VENV/bin/python3" \
    -DCATKIN_ENABLE_TESTING=ON -j"$(nproc)" "${targets[@]}" > "$BUILD_DIR/build.log" 2>&1 || {
      tail -n 60 "$BUILD_DIR/build.log" >&2
      log "build failed; full log: $BUILD_DIR/build.log" >&2
      return 1
    }
  log "build done (log: $BUILD_DIR/build.log)"
}

enter_workspace() {
  # catkin's setup scripts read unset variables; relax -u while sourcing.
  set +u
  # shellcheck disable=SC1091
  source "$ROOT/devel/setup.bash"
  set -u
  # Nodes use '#!/usr/bin/env python3': the workspace's venv python, which also sees Debian's rospy.
  export PATH="$VENV/bin:$PATH"
  export ROS_HOME="${ROS_HOME:-$BUILD_DIR/ros_home}"
  export PYTHONDONTWRITEBYTECODE=1
}

run_pytest() {
  local dirs=() d rc=0
  for d in "$ROOT"/src/*/test/unit "$ROOT"/tests/unit; do
    [ -d "$d" ] && dirs+=("$d")
  done
  if [ ${#dirs[@]} -eq 0 ]; then
    log "pytest: no unit test folders"
    return 0
  fi
  log "pytest: ${dirs[*]#$ROOT/}"
  mkdir -p "$RESULTS_DIR/pytest"
  "$VENV/bin/python" -m pytest -q -p no:cacheprovider --timeout=600 \
    --junitxml="$RESULTS_DIR/pytest/pytest.xml" "${dirs[@]}" || rc=$?
  # 5 = no tests collected: not a failure of the suite.
  [ "$rc" = 5 ] && rc=0
  return "$rc"
}

run_catkin_tests() {
  log "gtest + rostest: catkin_make run_tests"
  cd "$ROOT"
  catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE="$VENV/bin/python3" -j1 run_tests \
    > "$BUILD_DIR/run_tests.log" 2>&1 || {
      tail -n 60 "$BUILD_DIR/run_tests.log" >&2
      return 1
    }
  grep -E '^\[( +OK|  FAILED|  PASSED) |^\[ROSTEST\]|^SUMMARY|^ \* RESULT|^FAILURE' "$BUILD_DIR/run_tests.log" || true
}

do_test() {
  rm -rf "$RESULTS_DIR"
  build_workspace all tests
  enter_workspace
  local failures=0
  run_pytest || failures=$((failures + 1))
  run_catkin_tests || failures=$((failures + 1))
  # One summary over every JUnit result file (pytest, gtest, rostest).
  "$VENV/bin/python" "$ROOT/tools/test_summary.py" "$RESULTS_DIR" || failures=$((failures + 1))
  [ "$failures" = 0 ]
}

do_demo() {
  enter_workspace
  local args=()
  [ -n "$WORLD" ] && args+=("world:=$WORLD")
  local token
  token="$("$VENV/bin/python" -c 'import secrets; print(secrets.token_urlsafe(18))')"
  args+=("ocu_token:=$token")
  log "demo: roslaunch launch/demo.launch ${args[*]:-} (headless); it runs these nodes:"
  roslaunch --nodes "$ROOT/launch/demo.launch" "${args[@]}" | sed 's/^/[catkin_ws_setup]   /'
  log "demo: Operator Control Unit (open in a browser on this machine): http://127.0.0.1:8080/?token=$token"
  if [ -n "$DURATION" ]; then
    local rc=0
    timeout --signal=INT --kill-after=20 "$DURATION" roslaunch "$ROOT/launch/demo.launch" "${args[@]}" || rc=$?
    # 124: stopped by --duration, which is the expected end.
    if [ "$rc" = 124 ]; then log "demo: stopped after ${DURATION} s"; return 0; fi
    return "$rc"
  fi
  exec roslaunch "$ROOT/launch/demo.launch" "${args[@]}"
}

if [ "$SKIP_INSTALL" = 0 ]; then
  install_debian_packages
  install_venv
else
  log "skipping dependency installation (--skip-install)"
  [ -x "$VENV/bin/python" ] || { log "no virtualenv at $VENV: run without --skip-install once" >&2; exit 1; }
fi

case "$VERB" in
  build) build_workspace ;;
  test) do_test ;;
  demo) build_workspace; do_demo ;;
esac
