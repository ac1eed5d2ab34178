name: a
links: []
