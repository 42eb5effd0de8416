#!/usr/bin/env bash
# The window's test (ctest "gui"): runs `particlebox gui` under Xvfb and drives
# it with xdotool, then checks the event log (--log-events), a screenshot
# (--screenshot-after) and the dumped state (--dump-state) with gui_check.
#
#   test_gui.sh PARTICLEBOX GUI_CHECK
#
# 1. no display: `gui` exits 2 and points to `run --frames`
# 2. interactive: space (pause), S (single step), space (resume), drag the
#    restitution slider (its rect comes from the log's "widget" events),
#    click Reset, P (screenshot), Esc (quit); the log must show each, frames
#    advancing, and the new e applied
# 3. N changed through the slider's code path (--set-count-after), up and
#    down: every particle inside the box, none overlapping, ids 0..N-1
# 4. remembered settings: window size and scene written to
#    $XDG_CONFIG_HOME/particlebox and used by the next run
# 5. the floor's vibration: the A and f sliders change box.floor live; the
#    log's Gamma is A (2 pi f)^2 / g and the dumped state is still valid
# 6. a click in the panel, then a press on a particle in the box starts a
#    drag (the box gets the mouse back once the pointer leaves the panel)
# 7. a flowing fluid (taylor-green): the flow-speed slider changes
#    fluid.flow_speed live and the dumped state is still valid
set -euo pipefail

PB=${1:?usage: test_gui.sh PARTICLEBOX GUI_CHECK}
CHECK=${2:?usage: test_gui.sh PARTICLEBOX GUI_CHECK}
PB=$(readlink -f "$PB")
CHECK=$(readlink -f "$CHECK")

if [ "${3:-}" != "--inside-xvfb" ]; then
    for tool in xvfb-run xdotool; do
        command -v "$tool" >/dev/null || { echo "test_gui: $tool not found (scripts/install-deps)"; exit 1; }
    done
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
    cd "$work"

    # 1. no display
    set +e
    env -u DISPLAY -u WAYLAND_DISPLAY "$PB" gui >out.txt 2>err.txt
    rc=$?
    set -e
    [ "$rc" -eq 2 ] || { echo "FAIL: gui without a display exited $rc, expected 2"; cat err.txt; exit 1; }
    grep -q "run --frames" err.txt || { echo "FAIL: no 'run --frames' hint:"; cat err.txt; exit 1; }
    echo "ok: no display -> exit 2: $(cat err.txt)"

    # the rest inside a virtual X server
    export XDG_CONFIG_HOME="$work/config"
    exec timeout 90 xvfb-run -a -s "-screen 0 1280x800x24" bash "$0" "$PB" "$CHECK" --inside-xvfb "$work"
fi

work=$4
cd "$work"
export XDG_CONFIG_HOME="$work/config"

fail() {
    echo "FAIL: $*"
    [ -f "${EVLOG:-ev.jsonl}" ] && { echo "--- event log:"; tail -n 40 "${EVLOG:-ev.jsonl}"; }
    exit 1
}

# waits up to $2 s for a line matching $1 (grep -E) in file $3
wait_for() {
    local pattern=$1 seconds=$2 file=${3:-${EVLOG:-ev.jsonl}}
    local tries=$((seconds * 10))
    for ((i = 0; i < tries; ++i)); do
        grep -qE "$pattern" "$file" 2>/dev/null && return 0
        sleep 0.1
    done
    fail "no line matching '$pattern' in $file after ${seconds}s"
}

# prints "x0 y0 x1 y1" of a widget from the layout log ($EVLOG, default ev.jsonl)
widget() {
    grep "\"event\":\"widget\",\"key\":\"$1\"" "${EVLOG:-ev.jsonl}" | tail -n 1 |
        sed -E 's/.*"x0":([-0-9.]+),"y0":([-0-9.]+),"x1":([-0-9.]+),"y1":([-0-9.]+).*/\1 \2 \3 \4/'
}

# ---- 2. interactive --------------------------------------------------------------
"$PB" gui friction --panel-layout test --log-events ev.jsonl --exit-after-frames 4000 --max-fps 60 \
    --screenshot-after 20 shot.png --dump-state state_interactive.csv >app.out 2>app.err &
app=$!
wait_for '"event":"layout"' 20
read -r ex0 ey0 ex1 ey1 <<<"$(widget collision.restitution)"
read -r rx0 ry0 rx1 ry1 <<<"$(widget button.reset)"
read -r bx0 by0 bx1 by1 <<<"$(grep '"event":"layout"' ev.jsonl | head -n 1 |
    sed -E 's/.*"box":\[([-0-9.]+),([-0-9.]+),([-0-9.]+),([-0-9.]+)\].*/\1 \2 \3 \4/')"
interior() {  # the box interior "x0 y0 x1 y1" from a log's first layout event
    grep '"event":"layout"' "$1" | head -n 1 | sed -E 's/.*"interior":\[([-0-9.]+),([-0-9.]+),([-0-9.]+),([-0-9.]+)\].*/\1 \2 \3 \4/'
}
[ -n "${ex0:-}" ] && [ -n "${rx0:-}" ] && [ -n "${bx0:-}" ] || fail "widget rects missing from the log"
# arithmetic through awk: px EXPR rounds to a whole pixel, is EXPR is a test
px() { awk "BEGIN { printf \"%.0f\", $1 }"; }
is() { awk "BEGIN { exit !($1) }"; }
# no window manager under Xvfb: give the window the input focus ourselves
# (ImGui's SDL backend follows the mouse during a drag only in a focused window)
xdotool search --sync --name '^particlebox' windowfocus --sync
# the pointer over the box
xdotool mousemove "$(px "($bx0 + $bx1) / 2")" "$(px "$by1 - 5")"
sleep 0.3

xdotool key space
wait_for '"event":"pause"' 5
xdotool key s
wait_for '"event":"step"' 5
xdotool key space
wait_for '"event":"resume"' 5
echo "ok: space pauses, S steps, space resumes"

# drag the e slider from 80 % to 30 % of its width (e = 0.8 -> about 0.3)
sy=$(px "($ey0 + $ey1) / 2")
xa=$(px "$ex0 + 0.8 * ($ex1 - $ex0)")
xb=$(px "$ex0 + 0.3 * ($ex1 - $ex0)")
xdotool mousemove "$xa" "$sy"
sleep 0.2
xdotool mousedown 1
sleep 0.2
for f in 0.7 0.6 0.5 0.4; do
    xdotool mousemove "$(px "$ex0 + $f * ($ex1 - $ex0)")" "$sy"
    sleep 0.1
done
xdotool mousemove "$xb" "$sy"
sleep 0.2
xdotool mouseup 1
wait_for '"key":"collision.restitution"' 5
e_last=$(grep '"key":"collision.restitution"' ev.jsonl | tail -n 1 | sed -E 's/.*"value":([-0-9.eE+]+).*/\1/')
is "$e_last > 0.2 && $e_last < 0.45" || fail "e after the drag is $e_last, expected about 0.3"
echo "ok: slider drag applied collision.restitution = $e_last"

xdotool mousemove "$(px "($rx0 + $rx1) / 2")" "$(px "($ry0 + $ry1) / 2")"
sleep 0.2
xdotool click 1
wait_for '"event":"reset"' 5
echo "ok: Reset button"

xdotool mousemove "$(px "($bx0 + $bx1) / 2")" "$(px "$by1 - 5")"
sleep 0.2
xdotool key p
wait_for '"event":"screenshot".*particlebox-friction' 5
sleep 0.5
xdotool key Escape
wait "$app" || fail "the window exited with status $?"
grep -q '"event":"exit"' ev.jsonl || fail "no exit event"
frames=$(grep '"event":"exit"' ev.jsonl | sed -E 's/.*"frames":([0-9]+).*/\1/')
[ "$frames" -gt 30 ] || fail "only $frames frames"
last_t=$(grep '"event":"exit"' ev.jsonl | sed -E 's/.*"t":([-0-9.eE+]+).*/\1/')
is "$last_t > 0" || fail "simulated time did not advance after the reset (t = $last_t)"
# the value after the reset stays applied (reset rebuilds from the edited scene)
echo "ok: Esc quits after $frames frames (t = $last_t s after the reset)"
# particles visible: saturated (coloured) pixels inside the box interior
# shot.png: 35 disks of r = 0.02 m at 500 px/m, about 35 * 300 px
"$CHECK" png shot.png 200 3000 $(interior ev.jsonl) || fail "screenshot shot.png"
ls particlebox-friction-*.png >/dev/null || fail "P wrote no screenshot"
"$CHECK" png "$(ls particlebox-friction-*.png | head -n 1)" 200 3000 $(interior ev.jsonl) || fail "P screenshot"
"$CHECK" state state_interactive.csv 0.8 0.8 35 || fail "state after the interactive run"

# ---- 3. N changed live -------------------------------------------------------------
# gas: 3.5449 m box; 500 -> 1500 particles at frame 10
L=3.5449077018110318
"$PB" gui gas --set particles.count=500 --panel-layout test --log-events ev_up.jsonl --exit-after-frames 40 \
    --set-count-after 10 1500 --screenshot-after 35 shot_gas.png --dump-state state_up.csv >app.out 2>app.err ||
    fail "gas run failed: $(cat app.err)"
grep -q '"event":"count","from":500,"to":1500' ev_up.jsonl || fail "no 500 -> 1500 count event"
"$CHECK" state state_up.csv "$L" "$L" 1500 || fail "state after adding particles"
"$CHECK" png shot_gas.png 200 5000 $(interior ev_up.jsonl) || fail "screenshot shot_gas.png"
# friction: 35 -> 12
"$PB" gui friction --panel-layout test --log-events ev_down.jsonl --exit-after-frames 30 \
    --set-count-after 5 12 --dump-state state_down.csv >app.out 2>app.err || fail "friction run failed: $(cat app.err)"
grep -q '"event":"count","from":35,"to":12' ev_down.jsonl || fail "no 35 -> 12 count event"
"$CHECK" state state_down.csv 0.8 0.8 12 || fail "state after removing particles"
echo "ok: N changed live, up and down"

# ---- 4. remembered settings ------------------------------------------------------------
"$PB" gui haff --size 1000x700 --exit-after-frames 5 >app.out 2>app.err || fail "settings run 1: $(cat app.err)"
grep -q '^window_w = 1000$' config/particlebox/gui.ini || fail "window size not remembered: $(cat config/particlebox/gui.ini)"
grep -q '^scene = haff$' config/particlebox/gui.ini || fail "scene not remembered"
[ -f config/particlebox/imgui.ini ] || fail "no imgui.ini in the config dir"
"$PB" gui --exit-after-frames 5 --log-events ev_again.jsonl >app.out 2>app.err || fail "settings run 2: $(cat app.err)"
grep -q '"event":"start","scene":"haff"' ev_again.jsonl || fail "last scene not reopened"
grep -q '"event":"layout","width":1000,"height":700' ev_again.jsonl || fail "window size not reused"
[ ! -e gui.ini ] && [ ! -e imgui.ini ] || fail "settings written to the working directory"
echo "ok: window size and scene remembered in \$XDG_CONFIG_HOME/particlebox"

# ---- 5. floor vibration ------------------------------------------------------------
# bounce: one sphere under g = 9.81 in a 0.8 m box; A in [0, 0.08 m], f in [0, 100 Hz]
"$PB" gui bounce --panel-layout test --log-events ev_vib.jsonl --exit-after-frames 3000 --max-fps 60 \
    --dump-state state_vib.csv >app.out 2>app.err &
app=$!
EVLOG=ev_vib.jsonl  # read by widget, wait_for and fail
wait_for '"event":"layout"' 20
xdotool search --sync --name '^particlebox' windowfocus --sync
# drags a slider from $2 to $3 of its width
drag_slider() {
    local x0 y0 x1 y1
    read -r x0 y0 x1 y1 <<<"$(widget "$1")"
    [ -n "${x0:-}" ] || fail "no widget $1 in the log"
    local y
    y=$(px "($y0 + $y1) / 2")
    xdotool mousemove "$(px "$x0 + $2 * ($x1 - $x0)")" "$y"
    sleep 0.2
    xdotool mousedown 1
    sleep 0.2
    for f in 0.3 0.4; do
        xdotool mousemove "$(px "$x0 + (1 - $f) * $2 * ($x1 - $x0) + $f * $3 * ($x1 - $x0)")" "$y"
        sleep 0.1
    done
    xdotool mousemove "$(px "$x0 + $3 * ($x1 - $x0)")" "$y"
    sleep 0.2
    xdotool mouseup 1
}
drag_slider box.floor.amplitude 0.02 0.5
wait_for '"key":"box.floor.amplitude"' 5
drag_slider box.floor.frequency 0.02 0.3
wait_for '"key":"box.floor.frequency"' 5
sleep 0.3
xdotool key Escape
wait "$app" || fail "the vibration run exited with status $?"
last_vib=$(grep '"event":"vibration"' ev_vib.jsonl | tail -n 1)
[ -n "$last_vib" ] || fail "no vibration event"
A=$(sed -E 's/.*"amplitude":([-0-9.eE+]+).*/\1/' <<<"$last_vib")
F=$(sed -E 's/.*"frequency":([-0-9.eE+]+).*/\1/' <<<"$last_vib")
G=$(sed -E 's/.*"gamma":([-0-9.eE+]+).*/\1/' <<<"$last_vib")
is "$A > 0.025 && $A < 0.055" || fail "floor amplitude $A after the drag, expected about 0.04 m"
is "$F > 15 && $F < 45" || fail "floor frequency $F after the drag, expected about 30 Hz"
is "$G > 0 && (($G - $A * (2 * 3.14159265358979 * $F)^2 / 9.81) / $G)^2 < 1e-6" ||
    fail "Gamma $G is not A (2 pi f)^2 / g for A = $A, f = $F"
"$CHECK" state state_vib.csv 0.8 0.8 1 || fail "state after the vibration run"
echo "ok: floor vibration A = $A m, f = $F Hz, Gamma = $G"

# ---- 6. the box takes clicks after the panel had one ------------------------------------
# the initial state (paused: it stays so) gives particle 1's place
"$PB" gui friction --paused --panel-layout test --exit-after-frames 3 --dump-state state_pick0.csv >app.out 2>app.err ||
    fail "paused run failed: $(cat app.err)"
read -r p1x p1y <<<"$(awk -F, '$1 == 1 { print $2, $3 }' state_pick0.csv)"
[ -n "${p1x:-}" ] || fail "no particle 1 in state_pick0.csv"
EVLOG=ev_pick.jsonl
"$PB" gui friction --paused --panel-layout test --log-events ev_pick.jsonl --exit-after-frames 3000 --max-fps 60 \
    >app.out 2>app.err &
app=$!
wait_for '"event":"layout"' 20
xdotool search --sync --name '^particlebox' windowfocus --sync
read -r ix0 iy0 ix1 iy1 <<<"$(interior ev_pick.jsonl)"
read -r fx0 fy0 fx1 fy1 <<<"$(widget view.fast)"
xdotool mousemove "$(px "$fx0 + 8")" "$(px "($fy0 + $fy1) / 2")"
sleep 0.2
xdotool click 1
wait_for '"key":"view.fast","value":true' 5
qx=$(px "$ix0 + $p1x / 0.8 * ($ix1 - $ix0)")
qy=$(px "$iy1 - $p1y / 0.8 * ($iy1 - $iy0)")
xdotool mousemove "$qx" "$qy"
sleep 0.3
xdotool mousedown 1
wait_for '"event":"drag","id":1' 5
xdotool mousemove "$qx" "$((qy - 30))"
sleep 0.2
xdotool mouseup 1
wait_for '"event":"release","id":1' 5
xdotool key Escape
wait "$app" || fail "the pick run exited with status $?"
echo "ok: after a click in the panel, a press on particle 1 drags it"

# ---- 7. a flowing fluid: the flow-speed slider ---------------------------------------
# taylor-green: 200 spheres in a 0.1 m box (walled here, for gui_check's inside
# test; the cells' sides are streamlines), U0 = 0.02 m/s on a log slider over
# [1e-4, 1] m/s (0.02 sits at 0.58 of its width)
EVLOG=ev_flow.jsonl
"$PB" gui taylor-green --set box.boundary=walls --panel-layout test --log-events ev_flow.jsonl --exit-after-frames 3000 --max-fps 60 \
    --dump-state state_flow.csv >app.out 2>app.err &
app=$!
wait_for '"event":"layout"' 20
xdotool search --sync --name '^particlebox' windowfocus --sync
drag_slider fluid.flow_speed 0.58 0.8
wait_for '"key":"fluid.flow_speed"' 5
sleep 0.3
xdotool key Escape
wait "$app" || fail "the flow run exited with status $?"
U=$(grep '"key":"fluid.flow_speed"' ev_flow.jsonl | grep -v '"event":"widget"' | tail -n 1 |
    sed -E 's/.*"value":([-0-9.eE+]+).*/\1/')
is "$U > 0.05 && $U < 0.5" || fail "flow speed $U after the drag, expected about 0.16 m/s"
"$CHECK" state state_flow.csv 0.1 0.1 200 || fail "state after the flow run"
echo "ok: flow speed U0 = $U m/s"

echo "gui test: all passed"
