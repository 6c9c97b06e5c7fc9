# Language Only: answers from the question alone (SSPL's baseline b). The
# checkpoint is trained by `python -m hiprl.learning.language_only`.
_target_: hiprl.learning.agents.LanguageOnlyAgent
