# Sourced by the live test scripts: wait_ready FILE PID SECONDS returns 0 once FILE exists (the
# process PID wrote it: dds_probe or explorb-sim run --ready FILE), 1 if PID exited first or
# SECONDS passed, saying which.
wait_ready() {
  local file="$1" pid="$2" polls=$(($3 * 100))
  until [ -f "$file" ]; do
    kill -0 "$pid" 2>/dev/null || { echo "process $pid exited before it was ready"; return 1; }
    [ "$polls" -gt 0 ] || { echo "process $pid not ready after $3 s"; return 1; }
    sleep 0.01; polls=$((polls - 1))
  done
}
