# Sourced by the test scripts: `stage NAME COMMAND...` runs COMMAND and prints its time.
stage() {
  local name=$1 start=$SECONDS
  shift
  echo "== $name"
  "$@"
  echo "== $name: passed in $((SECONDS - start)) s"
}
