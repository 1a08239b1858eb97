# Delaunay FC team configuration (read by `python -m team start` and `python -m team.player`).
# Paths: formation_dir is relative to this file; formation files are relative to formation_dir.
team: DelaunayFC        # server team name: 1-15 characters of [A-Za-z0-9_+-]
host: 127.0.0.1
port: 6000              # the server's player port (the launcher's --port overrides it)
version: 19             # player protocol version: 18 or 19
synch: false            # true when the server runs with server::synch_mode=1
server_timeout: 5.0     # seconds without any server message before a player exits
formation_dir: formations
formations:             # one formation file per game situation; empty = use `normal`
  before_kick_off: before-kick-off.yaml   # kick-off positions (used for `move`)
  normal: normal.yaml                     # play_on positioning
  offense:
  defense:
  setplay:
