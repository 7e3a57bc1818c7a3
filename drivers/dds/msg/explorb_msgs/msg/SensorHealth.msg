string name                       # topic
float64 age                       # s since the last accepted sample
uint64 received
uint64 rejected
uint64 dropped
