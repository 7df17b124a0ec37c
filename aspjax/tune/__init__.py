"""``aspjax-tune``: the sensitivity matrix S of Eq. 5, which the paper leaves "to the
designer's judgment", searched by an evolution strategy (evosax) on training arenas and
tested against Table 1, the uniform matrix and AR 0 on arenas never trained on
(docs/tune.md). Importing it loads neither evosax nor matplotlib; the search does."""

from aspjax.tune.config import Geometry, HeldOut, Search as SearchConfig, Training, TuneConfig, load_tune_config

__all__ = ["Geometry", "HeldOut", "SearchConfig", "Training", "TuneConfig", "load_tune_config"]
