# Embodied Question Answering on EQA V1's question types, in the generated multi-room houses.
# question_type: location, color, color_room or relate; null asks all of them, in the split's order.
defaults:
  - override /simulator@_global_.simulator: house
_target_: hiprl.tasks.task.EQATask
question_type: null
