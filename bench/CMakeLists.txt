# bench: Google Benchmark programs (figures in docs/performance.md).
