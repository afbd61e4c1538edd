string name
float64 last_ms
float64 p50_ms
float64 p99_ms
float64 max_ms
uint64 count
