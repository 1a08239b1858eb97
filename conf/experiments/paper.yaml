# The paper's full matrix (Akiyama & Noda 2007, Tables 1 and 2): 3 methods x 3 sample sets, 50 halves
# each, against a fixed opponent. `python -m team.experiment plan conf/experiments/paper.yaml` lists it;
# docs/experiment.md has the field reference and the time estimate (hours on 2 cores).
name: paper
halves: 50              # halves (one match of one half each) per configuration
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
