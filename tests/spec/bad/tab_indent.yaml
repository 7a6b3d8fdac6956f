# expect: 3:9: invalid YAML
body:
	mass_kg: 1.0
