"""A run's report, with NumPy, SciPy and matplotlib only (no JAX): the intervals over the
independent units (``statistics``), trials.csv and the group statistics (``tables``), the
paper's claims and their verdicts (``claims``), the figures (``figures``), each stimulus's
section and figures (``stimuli``), a study's files (``study``) and the one writer of every
run's files (``report.write_outputs``). They read a :class:`aspjax.sweep.Results`; the
engine (:mod:`aspjax.sweep`) makes it, and ``aspjax-report`` (:mod:`aspjax.commands.report`)
reads one back from a folder."""
