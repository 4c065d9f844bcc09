# The settings of the shipped descriptor model's training run (models/README.md): each epoch draws this
# many steps afresh from the pairs / queries, so 20 epochs per stage fit about an hour on 2 cores.
train:
  local:
    steps_per_epoch: 60
  global:
    steps_per_epoch: 64
