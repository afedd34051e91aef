//! The fuzzer's bytes as arguments: [`Input`] reads them, [`Encoder`] writes them.
//!
//! The encoder writes the bytes that read back as chosen arguments, for the regression programs.

/// The fuzzer's bytes, read front to back; reads past the end give zeros.
pub struct Input<'a> {
    data: &'a [u8],
}

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Input { data }
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((&b, rest)) => {
                self.data = rest;
                b
            }
            None => 0,
        }
    }

    /// True once in `n` byte values.
    pub fn one_in(&mut self, n: u8) -> bool {
        self.byte().is_multiple_of(n)
    }

    pub fn bool(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    pub fn f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        b.iter_mut().for_each(|x| *x = self.byte());
        f64::from_le_bytes(b)
    }

    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.byte() as usize % items.len()]
    }

    /// The rest of the input.
    pub fn rest(&mut self) -> &'a [u8] {
        std::mem::take(&mut self.data)
    }
}

/// Bytes that an [`Input`] reads back as the arguments written, method for method.
#[derive(Default)]
pub struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    pub fn byte(&mut self, b: u8) -> &mut Self {
        self.bytes.push(b);
        self
    }

    /// What [`Input::one_in`] reads as `yes`.
    pub fn one_in(&mut self, n: u8, yes: bool) -> &mut Self {
        assert!(n > 1, "one in {n} is not a choice");
        self.byte(if yes { 0 } else { 1 })
    }

    pub fn bool(&mut self, b: bool) -> &mut Self {
        self.byte(u8::from(b))
    }

    /// What [`Input::pick`] reads as `item` (its first place in `items`).
    pub fn pick<T: PartialEq + std::fmt::Debug>(&mut self, items: &[T], item: T) -> &mut Self {
        let i = items
            .iter()
            .position(|x| *x == item)
            .unwrap_or_else(|| panic!("{item:?} is not one of {items:?}"));
        self.byte(u8::try_from(i).expect("a pool of at most 256 values"))
    }

    pub fn bytes(&self) -> Vec<u8> {
        self.bytes.clone()
    }

    /// The bytes of `args` alone.
    pub fn of(args: &impl Encode) -> Vec<u8> {
        let mut e = Encoder::default();
        args.encode(&mut e);
        e.bytes()
    }
}

/// Arguments that write themselves as the bytes their operation reads.
pub trait Encode {
    fn encode(&self, e: &mut Encoder);
}

/// No arguments.
impl Encode for () {
    fn encode(&self, _: &mut Encoder) {}
}
