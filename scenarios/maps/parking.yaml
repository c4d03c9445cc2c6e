# navband parking lot (paper Fig. 1): 40 m x 30 m, entrance in the west wall.
image: parking.pgm
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
