#!/usr/bin/env bash
# The preview window under Xvfb, as a user runs it: a converged preview shows what `vkmarch render`
# writes for the same view; a scripted resize recreates the swapchain; a broken then fixed scene
# file reloads without a crash, keeping the last good scene meanwhile; no validation message.
# Usage: preview_test.sh VKMARCH_EXE SCENES_DIR
set -euo pipefail
vkmarch=$1
scenes=$2
command -v xvfb-run >/dev/null || { echo "preview_test: xvfb-run missing (cmake/setup.sh installs xvfb)"; exit 1; }
work=$(mktemp -d)
# xvfb-run does not pass a signal on to its children (the preview, Xvfb): a background run gets a
# process group of its own (setsid), and stopping it stops the whole group.
stop() { for p in "$@"; do kill -TERM -- "-$p" 2>/dev/null || kill "$p" 2>/dev/null || true; done; }
trap 'stop $(jobs -p); rm -rf "$work"' EXIT
export VKMARCH_VALIDATION=fatal   # any validation message makes vkmarch exit non-zero
run() { xvfb-run -a -s "-screen 0 1280x800x24" "$vkmarch" "$@"; }

# 1. Converged preview == batch render of the same view (8-bit: within one sRGB level).
run preview "$scenes/spheres.json" --width 320 --height 180 --frames 6 --screenshot "$work/preview.png" 2> "$work/1.log" ||
  { echo "preview_test: preview failed"; cat "$work/1.log"; exit 1; }
"$vkmarch" render "$scenes/spheres.json" --width 320 --height 180 -o "$work/render.png" >/dev/null
oiiotool "$work/preview.png" "$work/render.png" --fail 0.0040 --warn 0.0040 --diff > "$work/diff.log" ||
  { echo "preview_test: the converged preview differs from the render"; cat "$work/diff.log"; exit 1; }
echo "preview_test: converged preview equals vkmarch render within one 8-bit level"

# 2. A scripted resize recreates the swapchain and the renderers at the new size.
run preview "$scenes/sphere.json" --width 320 --height 180 --frames 8 --resize-at 3 --resize-width 400 --resize-height 300 \
  --screenshot "$work/resized.png" 2> "$work/2.log" || { echo "preview_test: resize run failed"; cat "$work/2.log"; exit 1; }
grep -q "swapchain recreated at 400x300" "$work/2.log" || { echo "preview_test: no swapchain recreation"; cat "$work/2.log"; exit 1; }
oiiotool --info "$work/resized.png" | grep -q "400 x  300" || { echo "preview_test: screenshot not 400x300"; oiiotool --info "$work/resized.png"; exit 1; }
echo "preview_test: resize recreated the swapchain at 400x300"

# 3. Hot reload: broken, then fixed; the window stays up throughout.
cp "$scenes/sphere.json" "$work/scene.json"
setsid xvfb-run -a -s "-screen 0 1280x800x24" "$vkmarch" preview "$work/scene.json" --width 320 --height 180 \
  > "$work/3.out" 2> "$work/3.log" &
pid=$!
for _ in $(seq 1 100); do grep -q "keys:" "$work/3.log" 2>/dev/null && break; sleep 0.1; done
sleep 1
echo '{ "objects": [ { "type": "sphere", "radius": -1 } ] }' > "$work/scene.json"
for _ in $(seq 1 30); do grep -q "reload failed" "$work/3.log" && break; sleep 0.1; done
grep -q "reload failed, keeping the last good scene: .*scene.json: /objects/0/radius: must be greater than 0" "$work/3.log" ||
  { echo "preview_test: the broken scene was not reported"; cat "$work/3.log"; exit 1; }
sed 's/"radius": 1/"radius": 0.8/' "$scenes/sphere.json" > "$work/scene.json"
for _ in $(seq 1 30); do grep -q "reloaded" "$work/3.log" && break; sleep 0.1; done
grep -q "reloaded" "$work/3.log" || { echo "preview_test: the fixed scene was not reloaded"; cat "$work/3.log"; exit 1; }
kill -0 $pid 2>/dev/null || { echo "preview_test: the preview died"; cat "$work/3.log"; exit 1; }
stop $pid; wait $pid 2>/dev/null || true
if grep -q "validation" "$work/3.log"; then echo "preview_test: validation messages"; cat "$work/3.log"; exit 1; fi
echo "preview_test: hot reload reported the broken scene within a second and took the fixed one"

# 4. Key taps while frames render are all seen (key callbacks, not polled states): three quick P
#    taps during refinement write three numbered snapshots. Xvfb runs directly (no xvfb-run
#    authority file), so xdotool can send the keys to the window.
command -v xdotool >/dev/null || { echo "preview_test: xdotool missing (cmake/setup.sh installs it)"; exit 1; }
display=":$((100 + $$ % 800))"
setsid Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
for _ in $(seq 1 50); do DISPLAY=$display xdotool getmouselocation >/dev/null 2>&1 && break; sleep 0.1; done
DISPLAY=$display setsid "$vkmarch" preview "$scenes/whitted.json" --width 320 --height 180 --quality 4 \
  --snapshot "$work/snap.png" > "$work/4.out" 2> "$work/4.log" &
pid=$!
for _ in $(seq 1 100); do grep -q "keys:" "$work/4.log" 2>/dev/null && break; sleep 0.1; done
window=""
for _ in $(seq 1 50); do window=$(DISPLAY=$display xdotool search --name "vkmarch preview" 2>/dev/null | head -1); [ -n "$window" ] && break; sleep 0.1; done
[ -n "$window" ] || { echo "preview_test: no preview window"; cat "$work/4.log"; exit 1; }
sleep 1
DISPLAY=$display xdotool key --window "$window" --delay 20 p p p
for _ in $(seq 1 100); do [ "$(grep -c "wrote .*snap_000" "$work/4.log")" -ge 3 ] && break; sleep 0.1; done
stop $pid $xvfb; wait $pid 2>/dev/null || true
for n in 1 2 3; do
  [ -f "$work/snap_000$n.png" ] || { echo "preview_test: tap $n was lost (no snap_000$n.png)"; cat "$work/4.log"; exit 1; }
done
echo "preview_test: three quick taps wrote snap_0001.png to snap_0003.png"

# 5. --screenshot without --frames waits for convergence, then writes and exits.
run preview "$scenes/spheres.json" --width 160 --height 90 --screenshot "$work/converged.png" 2> "$work/5.log" ||
  { echo "preview_test: converging run failed"; cat "$work/5.log"; exit 1; }
grep -q "wrote .*converged.png" "$work/5.log" || { echo "preview_test: no screenshot at convergence"; cat "$work/5.log"; exit 1; }
echo "preview_test: --screenshot alone wrote the converged view and exited"

# 6. H draws the key help and status over the view (imgui through Vulkan, no validation message)
#    and takes it away again: the screen's top-left corner, read with xwd, changes when the overlay
#    is shown and is the plain view again when it is hidden.
command -v xwd >/dev/null && command -v ffmpeg >/dev/null ||
  { echo "preview_test: xwd or ffmpeg missing (cmake/setup.sh installs x11-apps and ffmpeg)"; exit 1; }
display=":$((901 + $$ % 800))"   # a display of its own: the last one's lock may outlive it a moment
setsid Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
for _ in $(seq 1 50); do DISPLAY=$display xdotool getmouselocation >/dev/null 2>&1 && break; sleep 0.1; done
DISPLAY=$display setsid "$vkmarch" preview "$scenes/spheres.json" --width 480 --height 270 > "$work/6.out" 2> "$work/6.log" &
pid=$!
for _ in $(seq 1 100); do grep -q "keys:" "$work/6.log" 2>/dev/null && break; sleep 0.1; done
window=""
for _ in $(seq 1 100); do window=$(DISPLAY=$display xdotool search --name "vkmarch preview" 2>/dev/null | head -1 || true); [ -n "$window" ] && break; sleep 0.1; done
[ -n "$window" ] || { echo "preview_test: no preview window"; cat "$work/6.log"; exit 1; }
grab() {  # the window's corner where the overlay sits, as PNG
  DISPLAY=$display xdotool windowmove --sync "$window" 0 0 >/dev/null 2>&1 || true
  DISPLAY=$display xwd -root -silent > "$work/screen.xwd"
  ffmpeg -v error -y -i "$work/screen.xwd" -vf crop=300:120:20:20 "$1"
}
sleep 3
grab "$work/plain.png"
DISPLAY=$display xdotool key --window "$window" h
sleep 2
grab "$work/help.png"
DISPLAY=$display xdotool key --window "$window" h
sleep 2
grab "$work/hidden.png"
stop $pid $xvfb; wait $pid 2>/dev/null || true
if grep -qi "validation\|no help overlay" "$work/6.log"; then echo "preview_test: overlay messages"; cat "$work/6.log"; exit 1; fi
oiiotool "$work/plain.png" "$work/hidden.png" --fail 0.004 --diff > "$work/diff6.log" ||
  { echo "preview_test: hiding the help did not restore the view"; cat "$work/diff6.log"; exit 1; }
if oiiotool "$work/plain.png" "$work/help.png" --fail 0.05 --failpercent 10 --diff > "$work/diff6.log"; then
  echo "preview_test: H drew no help over the view"; cat "$work/diff6.log"; exit 1
fi
echo "preview_test: H showed the help overlay and hid it again"
