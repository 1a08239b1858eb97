# Pilot run of the paper matrix: 9 configurations x 2 halves (about 25 min on 2 cores).
# python -m team.experiment run conf/experiments/pilot.yaml --out results/pilot.jsonl --log-root /tmp/pilot-logs
name: pilot
halves: 2               # a pilot: 2 halves per configuration (the paper used 50; the issue asks >= 10)
cycles: 3000            # cycles per half (a real half)
synch: true             # synch mode: as fast as the players think
seed: 1                 # half k of every configuration uses player::random_seed = seed + k
sets:                   # sample sets (relative to this file); NAME: FILE
  all: ../formations/paper-all.yaml
  biased: ../formations/paper-biased.yaml
  minimum: ../formations/paper-minimum.yaml
methods: [delaunay, ngnet, sbsp]   # configurations = every method x every set
ngnet: {}               # NGnet options (formations.ngnet.DEFAULTS: sigma_scale, eta, alpha, tol, max_epochs)
team: DelaunayFC
opponent:               # our own team with a fixed configuration ...
  name: Opponent
  method: delaunay
  set: all
  # ... or any start command, e.g.:
  # command: "/opt/src/helios-base/src/start.sh -h {host} -p {port} -t {team}"
keep_logs: games        # all | games (gzipped rcg + rcl only) | failed (nothing of successful halves)
