# benchmarks added with the engine
