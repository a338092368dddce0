# Filled in by the functional core.
