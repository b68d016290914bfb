"""Children's gait study of [child]: a 16-joint foot-to-foot chain, Table I inverse dynamics."""
