"""The touch-only reflex network (paper Fig. 1a) and its backprop training."""

from aspjax.train.io import ParamsFileError, content_hash, load_params, save_params
from aspjax.train.network import (
    N_INPUTS,
    N_SONAR,
    N_TOUCH,
    Params,
    apply,
    extend_inputs,
    init_params,
    net_input,
    readout,
    trained_bounds,
)
from aspjax.train.reflex import TrainConfig, pattern_table, reflex_dataset, train_touch_network, train_touch_networks

__all__ = [
    "N_INPUTS",
    "N_SONAR",
    "N_TOUCH",
    "Params",
    "ParamsFileError",
    "TrainConfig",
    "apply",
    "content_hash",
    "extend_inputs",
    "init_params",
    "load_params",
    "net_input",
    "pattern_table",
    "readout",
    "reflex_dataset",
    "save_params",
    "train_touch_network",
    "train_touch_networks",
    "trained_bounds",
]
