#!/usr/bin/env bash
# A small study (2 extractors, the short simulated F2 sequence), then its report.html opened
# in headless Chromium: every <img> must load (the page's own load handler counts them into
# the body's data-images-loaded="k/n") and the tables must be there.
# Usage: check_report_html.sh COMPARE_EXTRACTORS OUT_DIR
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
"$exe" --dataset sim-F2-short --extractors kstrong,ca --quiet --out "$out/study" > "$out/study.log"

chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
  echo "SKIPPED: chromium is not installed (scripts/install-deps.sh installs it)"
  exit 0
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
"$chrome" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --virtual-time-budget=10000 --dump-dom \
  "file://$(realpath "$out/study/report.html")" > "$out/dom.html" 2> "$out/chromium.log" &
pid=$!
for _ in $(seq 1 600); do  # at most 60 s
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
if kill -0 "$pid" 2> /dev/null; then
  kill "$pid"
  wait "$pid" || true
  echo "FAIL: chromium did not finish within 60 s"
  exit 1
fi
wait "$pid" || { echo "FAIL: chromium failed"; tail -20 "$out/chromium.log"; exit 1; }

images=$(grep -o '<img ' "$out/study/report.html" | wc -l)
tables=$(grep -o '<table>' "$out/dom.html" | wc -l)
loaded=$(grep -o 'data-images-loaded="[^"]*"' "$out/dom.html" | head -1)
echo "report.html: $images image(s), $tables table(s), $loaded"
[ "$images" -ge 5 ] || { echo "FAIL: expected at least 5 pictures"; exit 1; }
[ "$tables" -ge 1 ] || { echo "FAIL: no table in the rendered page"; exit 1; }
[ "$loaded" = "data-images-loaded=\"$images/$images\"" ] || { echo "FAIL: not every image loaded"; exit 1; }
grep -q '<td>kstrong</td>' "$out/dom.html" || { echo "FAIL: the kstrong row is missing"; exit 1; }
echo "PASS: every image loaded and the tables are present"
