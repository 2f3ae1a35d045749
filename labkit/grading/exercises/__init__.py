"""One module per lecture, each defining ``EXERCISES`` (see :mod:`labkit.grading.registry`)."""
