#!/usr/bin/env bash
# The Plugin Manager's Auto Load: a first paraview session (fresh settings) loads the plugin and
# ticks Auto Load, as the dialog does, and exits; its settings must then list the plugin with
# auto_load="1", and a second session with the same settings must have it loaded at start-up
# without loading it itself.
# Usage: test-autoload.sh <plugin.so> <source dir> <scratch dir>
set -euo pipefail
plugin="$1"
src="$2"
scratch="$3"
rm -rf "$scratch"
mkdir -p "$scratch"
export HOME="$scratch" XDG_CONFIG_HOME="$scratch/config"
OCTREEVOLUME_PLUGIN="$plugin" timeout 120 paraview "--script=$src/Testing/GUI/TestAutoLoadSet.py" --exit
ini="$(find "$XDG_CONFIG_HOME" -name 'ParaView*.ini' | head -1)"
[ -n "$ini" ] || { echo "no settings file written under $XDG_CONFIG_HOME"; exit 1; }
if ! grep -q 'OctreeVolume[^>]*auto_load=\\"1\\"\|OctreeVolume[^>]*auto_load="1"' "$ini"; then
  echo "the settings ($ini) do not auto-load OctreeVolume:"
  grep -i plugin "$ini" || true
  exit 1
fi
echo "settings: OctreeVolume marked auto_load=1 in $ini"
timeout 120 paraview "--script=$src/Testing/Representation/TestPluginLoaded.py" --exit
echo "second session: OctreeVolume loaded at start-up"
