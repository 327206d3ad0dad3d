# Sourced by the scripts that talk to the board's serial port (console, bench-check): sets
# `python` to a python3 that imports pyserial, installing Debian's python3-serial if none does.
# $1 names the calling script in its messages.

# Debian's python3-serial is for /usr/bin/python3; another python3 first on PATH may not see it.
find_serial_python() {
  local candidate
  for candidate in python3 /usr/bin/python3; do
    if "${candidate}" -c "import serial.tools.miniterm" >/dev/null 2>&1; then
      echo "${candidate}"
      return 0
    fi
  done
  return 1
}

require_serial_python() {
  local caller=$1
  if python=$(find_serial_python); then
    return 0
  fi
  echo "${caller}: installing python3-serial"
  local as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  { "${as_root[@]}" apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends python3-serial >/dev/null; } ||
    { echo "${caller}: could not install python3-serial (apt-get failed)" >&2; exit 1; }
  python=$(find_serial_python) ||
    { echo "${caller}: python3-serial installed, but no python3 imports it" >&2; exit 1; }
}
