"""Paper experiments (Tables I and II), latency benchmark, tables and figures."""
