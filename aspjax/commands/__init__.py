"""The command-line tools, one module each, and what they share (:mod:`aspjax.commands.common`)."""
