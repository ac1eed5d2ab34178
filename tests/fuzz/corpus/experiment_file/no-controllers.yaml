arm: ../../data/arms/nakayama2015.yaml
scenario: {q_initial_deg: [0, 0], duration: 1}
controllers: []
