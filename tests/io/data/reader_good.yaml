# Fixture for tests/io/test_case_reader.cpp: every kind of value the getters read.
name: drop ball
seed: 42
threads: 2
enabled: yes
ball:
  diameter: 88 mm
  mass: 2.78 kg
  drop: 0.11
speeds: [616 rpm, 281 rpm]
sizes: [4.75, 6.3, 9.5]
mode: choke
