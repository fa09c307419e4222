import measurements  # noqa: F401  (first: measurements.cpu_baseline pins the numeric kernels before numpy loads)
