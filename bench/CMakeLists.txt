# Benchmarks: programs that print a table; never timed unit tests.
