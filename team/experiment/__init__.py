"""Experiments of the paper (Akiyama & Noda 2007): positioning methods x sample sets over many halves.

``python -m team.experiment run conf/experiments/paper.yaml`` plays them (resumable, parallel, local
or on Dask), ``report`` makes Tables 1 and 2, ``positioning`` compares the methods without matches.
"""

from team.experiment.config import Configuration, Experiment, ExperimentError, MatchSpec, load_experiment

__all__ = ["Configuration", "Experiment", "ExperimentError", "MatchSpec", "load_experiment"]
