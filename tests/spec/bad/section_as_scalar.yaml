# expect: 2:9: wheels: expected a mapping of keys, found '60'
wheels: 60
