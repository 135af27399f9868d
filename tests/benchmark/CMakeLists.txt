# one Google Benchmark binary per file: rgbdlab_add_benchmark(NAME DEPS ...)
