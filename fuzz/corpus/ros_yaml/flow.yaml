{image: "map.pgm", resolution: 0.1, origin: [0, 0, 0], negate: false, occupied_thresh: 0.5, free_thresh: 0.2}
