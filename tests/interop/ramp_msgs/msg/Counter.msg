string name
string unit
uint64 value
