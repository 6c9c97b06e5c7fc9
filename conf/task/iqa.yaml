# Interactive Question Answering on IQUAD V1's question types, answers from our scenes.
# question_type: existence, counting or contains; null interleaves all three.
_target_: hiprl.tasks.task.IQATask
question_type: null
