# expect: 2:1: expected a mapping of keys
just some words
