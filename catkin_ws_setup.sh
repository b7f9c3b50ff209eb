#!/usr/bin/env bash
# One-command setup of the NIFTi catkin workspace on Debian 12.
#
#   bash catkin_ws_setup.sh [--skip-install]              install + build
#   bash catkin_ws_setup.sh test [--skip-install]         install + build + every test
#   bash catkin_ws_setup.sh demo [--skip-install] [--world NAME|PATH/world.yaml] [--rate R] [--duration S]
#                                [--report DIR] [--operator FILE]
#                                                         install + build + the mission, headless, its report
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
  demo       install + build + run the mission headless (launch/mission.launch): the operator played from a
             script, the mission report written; exits 0 when the mission was completed

options:
  --skip-install   do not check or install dependencies
  --world W        demo only: simulator world name or path to a world.yaml (default tunnel_accident)
  --rate R         demo only: simulated seconds per wall second; 0 = synchronous, as fast as the stack allows
                   (default 1)
  --duration S     demo only: end the mission after S simulated seconds (default: when the script is done)
  --report DIR     demo only: where the report goes (default missions/<world>-<date-time>/)
  --operator FILE  demo only: the operator script (default launch/operator/explore_and_report.yaml)
  -h, --help       show this help
EOF
}

log() { printf '[catkin_ws_setup] %s\n' "$*"; }
die_usage() { printf 'catkin_ws_setup.sh: %s\n\n' "$1" >&2; usage >&2; exit 2; }

VERB=build
SKIP_INSTALL=0
DURATION=""
WORLD=""
RATE=""
REPORT=""
OPERATOR=""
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
    --rate)
      [ $# -ge 2 ] || die_usage "--rate needs a number"
      [[ "$2" =~ ^[0-9]+([.][0-9]+)?$ ]] || die_usage "--rate needs a number >= 0, got '$2'"
      RATE="$2"; shift ;;
    --report)
      [ $# -ge 2 ] || die_usage "--report needs a folder"
      REPORT="$2"; shift ;;
    --operator)
      [ $# -ge 2 ] || die_usage "--operator needs an operator script (YAML)"
      [ -f "$2" ] || die_usage "--operator: no such file '$2'"
      OPERATOR="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift ;;
    -h|--help) usage; exit 0 ;;
    *) die_usage "unknown argument '$1'" ;;
  esac
  shift
done
if [ "$VERB" != demo ] && [ -n "$DURATION$WORLD$RATE$REPORT$OPERATOR" ]; then
  die_usage "--world, --rate, --duration, --report and --operator go with the demo verb"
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
  local world="${WORLD:-tunnel_accident}"
  if [ -f "$world" ]; then world="$(cd "$(dirname "$world")" && pwd)/$(basename "$world")"; fi
  local label
  label="$(basename "$( [ -f "$world" ] && dirname "$world" || echo "$world")" | tr -c 'A-Za-z0-9_.\n-' _)"
  local report="${REPORT:-$ROOT/missions/$label-$(date +%Y%m%d-%H%M%S)}"
  mkdir -p "$report"
  report="$(cd "$report" && pwd)"
  local args=("world:=$world" "report:=$report" "rate:=${RATE:-1}" "duration:=${DURATION:-0}")
  [ -n "$OPERATOR" ] && args+=("operator:=$OPERATOR")
  local token
  token="$("$VENV/bin/python" -c 'import secrets; print(secrets.token_urlsafe(18))')"
  args+=("ocu_token:=$token")
  log "demo: roslaunch launch/mission.launch ${args[*]/ocu_token:=*/ocu_token:=...} (headless); it runs these nodes:"
  roslaunch --nodes "$ROOT/launch/mission.launch" "${args[@]}" | sed 's/^/[catkin_ws_setup]   /'
  log "demo: Operator Control Unit (open in a browser on this machine): http://127.0.0.1:8080/?token=$token"
  log "demo: the report goes to $report"
  roslaunch "$ROOT/launch/mission.launch" "${args[@]}" || log "demo: roslaunch exited with status $?"
  if [ ! -f "$report/report.json" ]; then
    log "demo: no report was written" >&2
    return 1
  fi
  local line rc=0
  line="$("$VENV/bin/python" -m nifti_mission.summary "$report/report.json")" || rc=$?
  log "$line"
  return "$rc"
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
