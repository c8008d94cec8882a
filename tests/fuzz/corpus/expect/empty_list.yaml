expect: []
