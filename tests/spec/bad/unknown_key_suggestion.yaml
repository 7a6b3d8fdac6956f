# expect: 4:3: body.com_heigth_m: unknown key (did you mean 'com_height_m'?)
body:
  mass_kg: 0.9
  com_heigth_m: 0.04
