name: x
randomize: {[a]: [0, 1]}
