# Fig. 8 / claim R4: the baseline free-free aircraft with high blowing.
study: fig08_aircraft_high_blowing
description: baseline free-free aircraft, high blowing
base: [../configs/baseline.yaml, ../configs/high_blowing.yaml]
