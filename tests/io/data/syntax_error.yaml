# A YAML syntax error on line 4 (an unclosed flow sequence).
materials:
  ore:
    tn: [0.51, 11.95
    density: 2930 kg/m3
