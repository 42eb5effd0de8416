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
# 8. the added-mass toggle, the density slider (live: the masses follow),
#    the radius and box-width sliders (a new initial state on release): the
#    dumped state has those radii, masses and box
# 9. the plots column: the real-time factor is shown, the speed histogram
#    draws its Maxwell-Boltzmann curve (screenshot pixels) and goes when
#    switched off, the density field averages to N/A, velocity arrows draw,
#    trails follow every k-th particle and draw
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
    exec timeout 220 xvfb-run -a -s "-screen 0 1280x800x24" bash "$0" "$PB" "$CHECK" --inside-xvfb "$work"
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
# the floor oscillates about y = 0 with amplitude A: the sphere may be below y = r
"$CHECK" state state_vib.csv 0.8 0.8 1 "-$A" || fail "state after the vibration run"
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

# ---- 8. added mass, density, radius and box ---------------------------------------------
# gas: 1000 spheres of r = 0.02 m, 2500 kg/m3, in a 3.5449 m box
EVLOG=ev_ctl.jsonl
"$PB" gui gas --panel-layout test --log-events ev_ctl.jsonl --exit-after-frames 3000 --max-fps 60 \
    --dump-state state_ctl.csv >app.out 2>app.err &
app=$!
wait_for '"event":"layout"' 20
xdotool search --sync --name '^particlebox' windowfocus --sync
read -r cx0 cy0 cx1 cy1 <<<"$(widget fluid.added_mass)"
[ -n "${cx0:-}" ] || fail "no added-mass checkbox in the log"
xdotool mousemove "$(px "$cx0 + 8")" "$(px "($cy0 + $cy1) / 2")"
sleep 0.2
xdotool click 1
wait_for '"key":"fluid.added_mass","value":true' 5
# density: a log slider over [10, 20000] kg/m3 (2500 at 0.73 of it), to about 450
drag_slider particles.density 0.73 0.5
wait_for '"event":"set","key":"particles.density"' 5
# radius: a log slider over [1e-4, 0.354] m (0.02 at 0.65), to about 0.009; restarts on release
drag_slider particles.radius 0.65 0.55
wait_for '"key":"particles.radius".*"restarted":true' 5
# box width: a log slider over [W/5, 5 W] (W at 0.5), to about 4.9 m; restarts on release
drag_slider box.width 0.5 0.6
wait_for '"key":"box.width".*"restarted":true' 5
sleep 0.3
xdotool key Escape
wait "$app" || fail "the controls run exited with status $?"
last_value() {  # the value of the last "set" event of key $1
    grep "\"event\":\"set\",\"key\":\"$1\"" "$EVLOG" | tail -n 1 | sed -E 's/.*"value":([-0-9.eE+]+).*/\1/'
}
D=$(last_value particles.density)
R=$(last_value particles.radius)
W=$(last_value box.width)
is "$D > 200 && $D < 1000" || fail "density $D after the drag, expected about 450 kg/m3"
is "$R > 0.004 && $R < 0.016" || fail "radius $R after the drag, expected about 0.009 m"
is "$W > 4 && $W < 6" || fail "box width $W after the drag, expected about 4.9 m"
# the new state: every particle of radius R and mass 4/3 pi R^3 D, inside W x 3.5449, 1000 of them
"$CHECK" sizes state_ctl.csv "$R" "$D" || fail "radii and masses after the sliders"
"$CHECK" state state_ctl.csv "$W" "$L" 1000 || fail "state after the box-width slider"
echo "ok: added mass on, density $D kg/m3, radius $R m, box width $W m"

# ---- 9. the plots column: real time, histogram, field, arrows --------------------------------
EVLOG=ev_plot.jsonl
"$PB" gui gas --panel-layout test --log-events ev_plot.jsonl --exit-after-frames 3000 --max-fps 60 >app.out 2>app.err &
app=$!
wait_for '"event":"layout"' 20
xdotool search --sync --name '^particlebox' windowfocus --sync
# a measured, non-zero factor (the rate needs 0.2 s of frames first)
wait_for '"event":"real_time","sim_per_real":[-0-9.eE+]+,"text":"running at [0-9.]*[1-9][0-9.]*(×|x) real time' 10
echo "ok: $(grep -o '"text":"running[^"]*"' ev_plot.jsonl | tail -n 1)"
read -r hx0 hy0 hx1 hy1 <<<"$(widget plot.histogram)"
read -r ix0 iy0 ix1 iy1 <<<"$(interior ev_plot.jsonl)"
[ -n "${hx0:-}" ] || fail "no histogram rect in the log"
click_widget() {
    local x0 y0 x1 y1
    read -r x0 y0 x1 y1 <<<"$(widget "$1")"
    [ -n "${x0:-}" ] || fail "no widget $1 in the log"
    xdotool mousemove "$(px "$x0 + 8")" "$(px "($y0 + $y1) / 2")"
    sleep 0.2
    xdotool click 1
}
screenshot() {  # the Screenshot button; prints the file it wrote (runs in $(...): no globals)
    local before n
    before=$(grep -c '"event":"screenshot"' "$EVLOG" || true)
    click_widget button.screenshot
    for ((n = 0; n < 50; ++n)); do
        [ "$(grep -c '"event":"screenshot"' "$EVLOG" || true)" -gt "$before" ] && break
        sleep 0.1
    done
    grep '"event":"screenshot"' "$EVLOG" | tail -n 1 | sed -E 's/.*"file":"([^"]+)".*/\1/'
}
# the Maxwell-Boltzmann curve is the plots' only red (214, 39, 40): a line of
# about 1.5 px over the plot's width gives some hundreds of pixels
shot=$(screenshot)
[ -n "$shot" ] || fail "no screenshot"
"$CHECK" colour "$shot" 214 39 40 40 150 -1 "$hx0" "$hy0" "$hx1" "$hy1" || fail "no Maxwell-Boltzmann curve in $shot"
cp "$shot" shot_histogram.png
wait_for '"event":"measure".*"pressure":[0-9].*"histogram":true' 5
m=$(grep '"event":"measure"' ev_plot.jsonl | tail -n 1)
kT=$(sed -E 's/.*"kT":([-0-9.eE+]+).*/\1/' <<<"$m")
P=$(sed -E 's/.*"pressure":([-0-9.eE+]+|null).*/\1/' <<<"$m")
# kT: uniform speeds in [0, 0.1] m/s give (1/2) m <v^2> = m (0.1)^2 / 6 at the start, m = 0.0838 kg;
# the gas cools (e = 0.8), so below that and well above zero within the test's seconds
is "$kT > 1e-5 && $kT < 1.5e-4" || fail "kT = $kT J, expected below m (0.1 m/s)^2 / 6 = 1.4e-4 J"
is "$P > 0" || fail "pressure $P, expected > 0"
# switched off: the red curve is gone from the whole plots column (above the status line)
click_widget view.histogram
wait_for '"key":"view.histogram","value":false' 5
sleep 0.3
shot=$(screenshot)
"$CHECK" colour "$shot" 214 39 40 40 0 20 "$hx0" 0 1280 "$hy1" || fail "Maxwell-Boltzmann curve still drawn after switching it off"
# the number-density field: its mean over the cells is N / A exactly (every centre in one cell)
click_widget view.field.density
wait_for '"key":"view.field","value":"number density"' 5
wait_for '"event":"measure".*"field":"number density","field_top":[0-9]' 5
sleep 1.2
m=$(grep '"event":"measure".*"field":"number density"' ev_plot.jsonl | tail -n 1)
mean=$(sed -E 's/.*"field_mean":([-0-9.eE+]+).*/\1/' <<<"$m")
top=$(sed -E 's/.*"field_top":([-0-9.eE+]+).*/\1/' <<<"$m")
is "(($mean - 1000 / ($L * $L)) / $mean)^2 < 1e-18" || fail "field mean $mean, expected N/A = $(px "1000000 / ($L * $L)")e-3 /m2"
is "$top >= $mean && $top < 6 * $mean" || fail "field colour top $top, expected between the mean $mean and 6x"
click_widget view.field.off
wait_for '"key":"view.field","value":"off"' 5
# velocity arrows: white lines in the box, where nothing else is white
shot=$(screenshot)
"$CHECK" colour "$shot" 255 255 255 30 0 60 "$ix0" "$iy0" "$ix1" "$iy1" || fail "white in the box before the arrows"
click_widget view.arrows
wait_for '"key":"view.arrows","value":true' 5
sleep 0.3
shot=$(screenshot)
"$CHECK" colour "$shot" 255 255 255 30 500 -1 "$ix0" "$iy0" "$ix1" "$iy1" || fail "no velocity arrows in $shot"
# trails: the arrows off, then the paths of every 6th id (1000 / 150): ids 0, 6, .., 996 are 167
click_widget view.arrows
wait_for '"key":"view.arrows","value":false' 5
click_widget view.trails
wait_for '"key":"view.trails","value":true' 5
wait_for '"event":"measure".*"arrows":false,"trails":167' 5
sleep 1.5
shot=$(screenshot)
"$CHECK" colour "$shot" 255 255 255 30 300 -1 "$ix0" "$iy0" "$ix1" "$iy1" || fail "no trails in $shot"
cp "$shot" shot_trails.png
xdotool key Escape
wait "$app" || fail "the plots run exited with status $?"
echo "ok: histogram with its Maxwell-Boltzmann curve (kT = $kT J, P = $P N/m), density field mean $mean /m2 = N/A, arrows, trails"

echo "gui test: all passed"
