"""aspjax: artificial synaptic plasticity and batched conditioning experiments in JAX + MJX."""

__version__ = "0.2.0"
