# expect: 3:10: battery.cells: expected a whole number, found '3.5'
battery:
  cells: 3.5
