"""The seed reproduction (docs/validation.md): every statement of seeds 000-002 that the model can test, set
beside the model's number. It reads the simulator and trim APIs of ``rotor_env`` and lives outside the wheel
(it writes into the repository's docs folder): ``python -m validation [--quick|--only NAME|--fresh]``.
"""
