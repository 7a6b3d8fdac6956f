# expect: 2:1: expected a mapping of keys, found a list
- body
- wheels
