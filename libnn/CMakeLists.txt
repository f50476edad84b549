# strider_nn (tensors, layers, losses, optimizers, checkpoints) arrives with its own issue;
# it will know nothing about motion.
