# A tiny run of the machinery: 2 configurations x 1 half of 100 cycles (about 20 s a half).
name: smoke
halves: 1
cycles: 100
synch: true
seed: 1
sets:
  all: ../formations/paper-all.yaml
  biased: ../formations/paper-biased.yaml
configurations:
  - {method: delaunay, set: all}
  - {method: ngnet, set: biased}
opponent: {name: Opponent, method: sbsp, set: all}
keep_logs: games
