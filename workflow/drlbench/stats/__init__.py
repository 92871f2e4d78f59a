"""Small pure functions over arrays: episode metrics, Student-t and Welch intervals, tests and seeds needed, aggregates of normalized scores with stratified bootstrap intervals."""
