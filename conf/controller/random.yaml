# Random navigation steps and a random answer: a floor for smoke tests.
_target_: hiprl.controllers.agents.RandomAgent
steps: 20
seed: 0
