# expect: 2:1: a config or study file must be a map of keys, got the text 'just some words'
just some words
