"""The touch-only reflex network and its backprop training."""
