"""The command-line tools, one module each, and what they share (:mod:`aspjax.commands.common`; the
sweep's second process for its figures, :mod:`aspjax.commands.figure_worker`)."""
