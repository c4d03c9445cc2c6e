//! Counts in words for reports and summaries: "1 class", "2 classes".

/// `n` and the noun in its number: `count(1, "safe stop", "safe stops")` is "1 safe stop".
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

#[cfg(test)]
mod tests {
    #[test]
    fn one_is_singular_and_the_rest_plural() {
        assert_eq!(super::count(1, "class", "classes"), "1 class");
        assert_eq!(super::count(0, "class", "classes"), "0 classes");
        assert_eq!(super::count(3, "safe stop", "safe stops"), "3 safe stops");
    }
}
